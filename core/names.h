// Names that become file or directory names (experiments, styles, sweep points): checked
// character by character (no std::regex: libstdc++'s recursion overflowed the stack on a
// 30,000-character name), bounded in length, and never "." or "..".
#pragma once

#include <string>

namespace stylecost {

// At most this many characters in an experiment or style name; a sweep point's name (the
// experiment's name and the overridden values) at most kMaxPointNameLength. Both stay well
// under the 255 bytes a file name may have, with room for suffixes such as "_featurized.json".
constexpr size_t kMaxNameLength = 128;
constexpr size_t kMaxPointNameLength = 200;

enum class NameKind {
  kDirectory,  // letters, digits, '_', '-', '.'; not "." or ".." (an experiment, a sweep point)
  kIdentifier  // a lower-case letter, then lower-case letters, digits, '_' (a style)
};

// Empty when `name` is usable; otherwise what was expected ("expected at most 128 characters,
// got 30000", "'..' is not a usable directory name").
std::string NameError(const std::string& name, NameKind kind, size_t max = kMaxNameLength);

}  // namespace stylecost

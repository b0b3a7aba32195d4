// Error types. User input errors (files, flags) throw InputError with a message that names the
// file, line and field; internal invariants throw std::logic_error.
#pragma once

#include <stdexcept>
#include <string>

namespace stylecost {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a message quotes of the input: at most max characters ("..." after a cut), so that a
// 1 MB feature name gives a short message.
// Control characters (a NUL, a newline, ESC) become '?': a message is one line of text.
inline std::string Excerpt(const std::string& s, size_t max = 80) {
  std::string out = s.size() <= max ? s : s.substr(0, max - 3) + "...";
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return out;
}

}  // namespace stylecost

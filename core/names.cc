#include "core/names.h"

namespace stylecost {

std::string NameError(const std::string& name, NameKind kind, size_t max) {
  if (name.empty()) return "expected a name, got an empty one";
  if (name.size() > max)
    return "expected at most " + std::to_string(max) + " characters, got " +
           std::to_string(name.size());
  if (kind == NameKind::kDirectory) {
    if (name == "." || name == "..")
      return "'" + name + "' is not a usable directory name (it names the output directory)";
    for (const char ch : name) {
      const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                      (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' || ch == '.';
      if (!ok) return "expected letters, digits, '_', '-' or '.' (it names the output directory)";
    }
    return "";
  }
  if (!(name[0] >= 'a' && name[0] <= 'z'))
    return "expected lower-case letters, digits and '_', starting with a letter (it names files)";
  for (const char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_';
    if (!ok)
      return "expected lower-case letters, digits and '_', starting with a letter (it names "
             "files)";
  }
  return "";
}

}  // namespace stylecost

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
inline std::string Excerpt(const std::string& s, size_t max = 80) {
  return s.size() <= max ? s : s.substr(0, max - 3) + "...";
}

}  // namespace stylecost

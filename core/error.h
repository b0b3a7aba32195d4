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

}  // namespace stylecost

#pragma once
// Errors at I/O and configuration boundaries. The CLI maps InputError to exit code 2 and prints
// what() as one line.

#include <stdexcept>
#include <string>

namespace mortonplan {

/// Bad input: a malformed file, a missing or non-numeric field, a bad flag value. The message is
/// one line and names the file (or flag), the element and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mortonplan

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
  /// The message is made one line here (one_line: each line feed and carriage return becomes a
  /// space), because messages quote the input (a value, a name, a file's text), which may hold them.
  explicit InputError(const std::string& what);
  explicit InputError(const char* what) : InputError(std::string(what)) {}
};

}  // namespace mortonplan

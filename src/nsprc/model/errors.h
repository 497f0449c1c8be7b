#pragma once

#include <stdexcept>
#include <string>

namespace nsprc {

// Bad user input: an unknown name, a malformed file, a non-finite or out-of-range value.
// The message names the offending input so the CLI can print it as is.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The environment refused to store a result (a full disk, a folder made read-only during the
// run): not bad input and not a bug. The message names the path and the operating system's reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace nsprc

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

}  // namespace nsprc

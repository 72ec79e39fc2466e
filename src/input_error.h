// The one exception type for bad user input: its message is one line that names
// the parameter; the command line turns it into exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace magchain {

class InputError : public std::runtime_error {
public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

} // namespace magchain

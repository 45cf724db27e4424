#pragma once
// A command-line option that the libraries under tools/cli find they cannot
// honour (a list that cannot be flown, a flag that needs another): option()
// names it ("--maps"), what() says why. The command line reports it as it
// reports its own option errors ("--maps: expected ...", exit 2).

#include <stdexcept>
#include <string>
#include <utility>

namespace asaa::tools {

class OptionError : public std::invalid_argument {
 public:
  OptionError(std::string option, const std::string& message)
      : std::invalid_argument(message), option_(std::move(option)) {}
  /// The option as the user typed it, e.g. "--pedestrians".
  const std::string& option() const { return option_; }

 private:
  std::string option_;
};

}  // namespace asaa::tools

#pragma once
// Runs a command line the way a user's shell would, for the end-to-end tests of `tessera`.
#include <string>

namespace tessera::testing {

struct CommandResult {
  int code = -1;    ///< exit status; -1 if the command could not be started or was killed
  std::string out;  ///< stdout and stderr, interleaved as the process wrote them
};

/// Runs `command_line` through /bin/sh with stderr merged into stdout.
CommandResult runCommand(const std::string& command_line);

}  // namespace tessera::testing

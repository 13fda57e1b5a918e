#pragma once
/// Runs a program to completion and captures its exit code, stdout and stderr. For tests only.

#include <string>
#include <vector>

namespace hybridarm::test {

struct ProcessResult {
  int exit_code = -1;  ///< the exit status, or 128 + signal number
  std::string out;
  std::string err;
};

/// Runs `argv[0]` with the given arguments (no shell). Throws std::runtime_error if it cannot start.
ProcessResult runProcess(const std::vector<std::string>& argv);

}  // namespace hybridarm::test

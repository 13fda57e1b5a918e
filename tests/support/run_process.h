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

/// Changes to the child's environment: variables to remove, then "NAME=value" to set.
struct EnvChanges {
  std::vector<std::string> unset;
  std::vector<std::string> set;
};

/// Runs `argv[0]` with the given arguments (no shell). Throws std::runtime_error if it cannot
/// start.
ProcessResult runProcess(const std::vector<std::string>& argv);
/// The same with this process's environment changed by `env` for the child.
ProcessResult runProcess(const std::vector<std::string>& argv, const EnvChanges& env);

}  // namespace hybridarm::test

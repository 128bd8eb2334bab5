// Child processes of `touchline batch`: analyze runs (output appended to a
// log file, a thread budget in the environment, SIGTERM when batch dies)
// and the Slurm commands (output captured). No shell: arguments need no
// quoting.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "touchline/util/status.h"

namespace touchline::batch::internal {

// Starts argv (argv[0] a path, or looked up on PATH) with stdout and stderr
// appended to `log`, `env` added to the environment, and SIGTERM delivered
// to it if this process dies first (so a killed batch leaves no orphan
// analyze running on). Returns the child's pid.
Result<pid_t> StartLogged(const std::vector<std::string>& argv,
                          const std::map<std::string, std::string>& env,
                          const std::filesystem::path& log);

// Waits for a child: its exit code, or 128 + signal when a signal ended it.
int WaitChild(pid_t pid);

struct Captured {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs argv to the end, capturing stdout and stderr. A program that cannot
// be started is kNotFound naming it.
Result<Captured> RunCaptured(const std::vector<std::string>& argv,
                             const std::map<std::string, std::string>& env = {});

}  // namespace touchline::batch::internal

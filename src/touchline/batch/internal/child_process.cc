#include "touchline/batch/internal/child_process.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "touchline/util/file.h"

namespace touchline::batch::internal {

namespace {

std::vector<char*> Argv(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const auto& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

// In the child, after fork: environment, then exec; reports exec failure
// through `err_fd` (errno) and exits 127.
[[noreturn]] void ExecChild(const std::vector<std::string>& argv,
                            const std::map<std::string, std::string>& env, int err_fd) {
  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  auto args = Argv(argv);
  execvp(args[0], args.data());
  int e = errno;
  if (err_fd >= 0) (void)!write(err_fd, &e, sizeof e);
  _exit(127);
}

std::string ReadAll(int fd) {
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd, buf, sizeof buf)) > 0) out.append(buf, static_cast<size_t>(n));
  return out;
}

}  // namespace

Result<pid_t> StartLogged(const std::vector<std::string>& argv,
                          const std::map<std::string, std::string>& env,
                          const std::filesystem::path& log) {
  if (argv.empty()) return InvalidArgument("no program to run");
  int log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0)
    return IoError(fmt::format("cannot open log '{}': {}", log.string(), std::strerror(errno)));
  int err_pipe[2];
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    close(log_fd);
    return IoError("pipe failed");
  }
  const pid_t parent = getpid();
  pid_t pid = fork();
  if (pid < 0) {
    close(log_fd);
    close(err_pipe[0]);
    close(err_pipe[1]);
    return IoError("fork failed");
  }
  if (pid == 0) {
    close(err_pipe[0]);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(128 + SIGTERM);  // The parent died before prctl.
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    // Our own signal dispositions must not leak into analyze.
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    ExecChild(argv, env, err_pipe[1]);
  }
  close(log_fd);
  close(err_pipe[1]);
  int child_errno = 0;
  ssize_t n = read(err_pipe[0], &child_errno, sizeof child_errno);
  close(err_pipe[0]);
  if (n == sizeof child_errno) {
    waitpid(pid, nullptr, 0);
    return NotFound(fmt::format("cannot run '{}': {}", argv[0], std::strerror(child_errno)));
  }
  return pid;
}

int WaitChild(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

Result<Captured> RunCaptured(const std::vector<std::string>& argv,
                             const std::map<std::string, std::string>& env) {
  if (argv.empty()) return InvalidArgument("no program to run");
  const auto dir = std::filesystem::temp_directory_path();
  std::string stem =
      fmt::format("touchline_batch_{}_{}", getpid(), reinterpret_cast<std::uintptr_t>(&argv));
  const auto out_path = dir / (stem + ".out");
  const auto err_path = dir / (stem + ".err");
  int out_fd = open(out_path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  int err_fd = open(err_path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  int err_pipe[2];
  if (out_fd < 0 || err_fd < 0 || pipe2(err_pipe, O_CLOEXEC) != 0) {
    if (out_fd >= 0) close(out_fd);
    if (err_fd >= 0) close(err_fd);
    return IoError("cannot capture the output of " + argv[0]);
  }
  pid_t pid = fork();
  if (pid == 0) {
    close(err_pipe[0]);
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    ExecChild(argv, env, err_pipe[1]);
  }
  close(err_pipe[1]);
  int child_errno = 0;
  ssize_t n = pid > 0 ? read(err_pipe[0], &child_errno, sizeof child_errno) : 0;
  close(err_pipe[0]);
  Captured c;
  if (pid > 0) c.exit_code = WaitChild(pid);
  lseek(out_fd, 0, SEEK_SET);
  lseek(err_fd, 0, SEEK_SET);
  c.out = ReadAll(out_fd);
  c.err = ReadAll(err_fd);
  close(out_fd);
  close(err_fd);
  std::error_code ec;
  std::filesystem::remove(out_path, ec);
  std::filesystem::remove(err_path, ec);
  if (pid < 0) return IoError("fork failed");
  if (n == sizeof child_errno) {
    return NotFound(fmt::format("cannot run '{}': {}", argv[0], std::strerror(child_errno)));
  }
  return c;
}

}  // namespace touchline::batch::internal

#include "touchline/testing/services.h"

#include <gtest/gtest.h>
#include <stdio.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <mutex>

namespace touchline::testing {

namespace {

std::filesystem::path ServicesScript(const char* name) {
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path().parent_path() /
         "scripts" / "services" / name;
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A service started by a script in a fresh temporary folder and stopped
// (same script, "stop") when the binary exits.
struct Service {
  std::string script;
  std::filesystem::path dir;
  std::string value;  // What "start" printed after KEY=.
  std::string error;  // Why it did not start; empty when it did.
  bool started = false;

  void Start(const char* script_name, const char* key) {
    script = ServicesScript(script_name).string();
    char tmpl[] = "/tmp/tl-svc-XXXXXX";
    if (!mkdtemp(tmpl)) {
      error = "cannot create a temporary folder under /tmp";
      return;
    }
    dir = tmpl;
    ShellResult r = RunShell("bash " + Quote(script) + " start " + Quote(dir.string()));
    const std::string prefix = std::string(key) + "=";
    auto pos = r.output.find(prefix);
    if (r.exit_code != 0 || pos == std::string::npos) {
      error = script + " start " + dir.string() + " failed (exit " + std::to_string(r.exit_code) +
              "):\n" + r.output;
      Stop();
      return;
    }
    auto end = r.output.find('\n', pos);
    value =
        r.output.substr(pos + prefix.size(),
                        end == std::string::npos ? std::string::npos : end - pos - prefix.size());
    started = true;
  }

  void Stop() {
    if (dir.empty()) return;
    RunShell("bash " + Quote(script) + " stop " + Quote(dir.string()));
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    dir.clear();
    started = false;
  }

  ~Service() { Stop(); }
};

// Started on first use; the destructor of the function-local static stops it.
Service& Postgres() {
  static Service service;
  static std::once_flag once;
  std::call_once(once, [] { service.Start("postgres.sh", "TOUCHLINE_PG_URI"); });
  return service;
}

Service& Slurm() {
  static Service service;
  static std::once_flag once;
  std::call_once(once, [] { service.Start("slurm.sh", "SLURM_CONF"); });
  return service;
}

}  // namespace

ShellResult RunShell(const std::string& command) {
  ShellResult r;
  std::string cmd = command + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) r.output.append(buffer, n);
  int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string PostgresAdminUri() {
  Service& pg = Postgres();
  if (!pg.started) {
    ADD_FAILURE() << "PostgreSQL test cluster did not start: " << pg.error;
    return "";
  }
  return pg.value;
}

std::string NewPostgresDatabase() {
  if (PostgresAdminUri().empty()) return "";
  static std::atomic<int> counter{0};
  const std::string name =
      "t" + std::to_string(::getpid()) + "_" + std::to_string(counter.fetch_add(1));
  Service& pg = Postgres();
  ShellResult r =
      RunShell("bash " + Quote(pg.script) + " createdb " + Quote(pg.dir.string()) + " " + name);
  if (r.exit_code != 0) {
    ADD_FAILURE() << "cannot create test database " << name << ": " << r.output;
    return "";
  }
  while (!r.output.empty() && (r.output.back() == '\n' || r.output.back() == ' '))
    r.output.pop_back();
  return r.output;
}

std::filesystem::path SlurmConf() {
  Service& slurm = Slurm();
  if (!slurm.started) {
    ADD_FAILURE() << "Slurm test cluster did not start: " << slurm.error;
    return {};
  }
  return slurm.value;
}

}  // namespace touchline::testing

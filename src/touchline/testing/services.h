// Real services for tests, started by the test itself (no skipping): a
// throw-away PostgreSQL 15 cluster and a single-node Slurm cluster on
// localhost, each started at most once per test binary (on first use) and
// stopped when the binary exits. Both are driven by the scripts in
// scripts/services/, which anyone can also run by hand. When a service
// cannot start, the calling test FAILS with the script's reason.
//
// Test binaries that use them run all their cases in one process (CTest
// registers such a binary as one test, e.g. tagging/suite/), so the service
// starts once per binary.
#pragma once

#include <filesystem>
#include <string>

namespace touchline::testing {

// URI of a new, empty database on the shared PostgreSQL cluster
// (postgresql://touchline@/NAME?host=SOCKET_DIR); "" after ADD_FAILURE.
std::string NewPostgresDatabase();
// URI of the cluster's maintenance database ("postgres"); "" after ADD_FAILURE.
std::string PostgresAdminUri();

// slurm.conf of the shared single-node Slurm cluster (set SLURM_CONF to it
// for sbatch/squeue); empty after ADD_FAILURE.
std::filesystem::path SlurmConf();

// Runs `bash -c command`, returning its exit code and its stdout+stderr.
struct ShellResult {
  int exit_code = -1;
  std::string output;
};
ShellResult RunShell(const std::string& command);

}  // namespace touchline::testing

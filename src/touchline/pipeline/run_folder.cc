#include "touchline/pipeline/run_folder.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "touchline/pipeline/checkpoint.h"
#include "touchline/util/log.h"

namespace touchline {

namespace fs = std::filesystem;

const std::vector<std::string>& AnalyzeOutputFiles() {
  static const std::vector<std::string> names = {
      "tracks.csv",
      "mot_results.txt",
      "soccernet_gsr.json",
      "soccernet_gsr.images.part",
      "soccernet_gsr.annotations.part",
      "frames.csv",
      "tracks_pass1.csv",
      "annotated.mp4",
      "radar.mp4",
      "pose.csv",
      "biomechanics.csv",
      "events.json",
      "events.csv",
      "checkpoint.bin",
      "summary.json",
  };
  return names;
}

namespace {

bool IsOutputName(const std::string& name) {
  const auto& names = AnalyzeOutputFiles();
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool IsIntermediate(const std::string& name) {
  return name.size() > 5 && name.compare(name.size() - 5, 5, ".part") == 0;
}

}  // namespace

Result<RunFolder> RunFolder::Open(const fs::path& out_dir, bool overwrite) {
  return OpenImpl(out_dir, overwrite, false);
}

Result<RunFolder> RunFolder::OpenForResume(const fs::path& out_dir) {
  return OpenImpl(out_dir, false, true);
}

Result<RunFolder> RunFolder::OpenImpl(const fs::path& out_dir, bool overwrite, bool resume) {
  RunFolder folder;
  folder.out_dir_ = out_dir;
  folder.overwrite_ = overwrite;
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) {
    return InvalidArgument(fmt::format("--out '{}' is a file, not a folder", out_dir.string()));
  }
  if (!fs::exists(out_dir, ec)) {
    fs::create_directories(out_dir, ec);
    if (ec) {
      return IoError(
          fmt::format("cannot create output folder '{}': {}", out_dir.string(), ec.message()));
    }
    folder.created_out_dir_ = true;
  }
  folder.lock_fd_ = ::open(out_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (folder.lock_fd_ < 0) {
    return IoError(
        fmt::format("cannot open output folder '{}': {}", out_dir.string(), std::strerror(errno)));
  }
  if (::flock(folder.lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    return FailedPrecondition(fmt::format(
        "another touchline analyze is writing into '{}'; wait for it or choose another --out",
        out_dir.string()));
  }
  std::vector<std::string> outputs, stale;
  for (const auto& entry : fs::directory_iterator(out_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (IsOutputName(name)) outputs.push_back(name);
    if (name.starts_with(kStagingPrefix)) stale.push_back(name);
  }
  if (ec) {
    return IoError(
        fmt::format("cannot list output folder '{}': {}", out_dir.string(), ec.message()));
  }
  std::sort(outputs.begin(), outputs.end());
  std::sort(stale.begin(), stale.end());
  for (const auto& name : stale) folder.left_staging_.push_back(out_dir / name);
  if (resume) return folder;
  if (!outputs.empty() && !overwrite) {
    std::string list;
    for (size_t i = 0; i < outputs.size() && i < 4; ++i) list += (i ? ", " : "") + outputs[i];
    if (outputs.size() > 4) list += ", ...";
    const bool resumable =
        std::find(outputs.begin(), outputs.end(), kCheckpointFile) != outputs.end();
    return FailedPrecondition(fmt::format(
        "'{}' holds the outputs of another run ({}); {}use --overwrite to replace them, or choose "
        "another --out",
        out_dir.string(), list,
        resumable ? "it ended with a checkpoint: use --resume to continue it, " : ""));
  }
  // We hold the lock, so no staging folder found here belongs to a live run.
  for (const auto& name : stale) {
    LogWarning(
        "'{}' was left by an analyze run that did not finish; kept ({}delete it when its "
        "files are not needed)",
        (out_dir / name).string(),
        fs::exists(out_dir / name / kCheckpointFile, ec)
            ? "it holds a checkpoint: continue it with analyze --resume, or "
            : "");
  }
  TL_RETURN_IF_ERROR(folder.CreateStaging());
  return folder;
}

Status RunFolder::CreateStaging() {
  std::string pattern =
      (out_dir_ / fmt::format("{}{}-XXXXXX", kStagingPrefix, static_cast<long>(::getpid())))
          .string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    return IoError(fmt::format("cannot create a staging folder in '{}': {}", out_dir_.string(),
                               std::strerror(errno)));
  }
  staging_dir_ = pattern;
  return OkStatus();
}

RunFolder::RunFolder(RunFolder&& other) noexcept
    : out_dir_(std::move(other.out_dir_)),
      staging_dir_(std::move(other.staging_dir_)),
      overwrite_(other.overwrite_),
      created_out_dir_(other.created_out_dir_),
      lock_fd_(other.lock_fd_),
      left_staging_(std::move(other.left_staging_)) {
  other.lock_fd_ = -1;
}

RunFolder::~RunFolder() {
  // A run that neither published nor discarded (an early return) leaves its
  // staging folder for the user: it is never deleted behind their back.
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

Status RunFolder::Publish() {
  std::error_code ec;
  std::vector<std::string> staged;
  for (const auto& entry : fs::directory_iterator(staging_dir_, ec)) {
    staged.push_back(entry.path().filename().string());
  }
  if (ec) {
    return IoError(
        fmt::format("cannot list staging folder '{}': {}", staging_dir_.string(), ec.message()));
  }
  auto kept_in_staging = [&](const std::string& what) {
    return IoError(fmt::format("{}; this run's outputs are in '{}'", what, staging_dir_.string()));
  };
  for (const auto& name : staged) {
    if (!IsIntermediate(name) && fs::exists(out_dir_ / name, ec) && !overwrite_) {
      return kept_in_staging(
          fmt::format("'{}' exists and --overwrite was not given", (out_dir_ / name).string()));
    }
  }
  if (overwrite_) {
    for (const auto& name : AnalyzeOutputFiles()) {
      if (std::find(staged.begin(), staged.end(), name) != staged.end()) continue;
      if (fs::is_regular_file(out_dir_ / name, ec) && !fs::remove(out_dir_ / name, ec)) {
        return kept_in_staging(fmt::format("cannot remove the earlier run's '{}': {}",
                                           (out_dir_ / name).string(), ec.message()));
      }
    }
  }
  // summary.json last: its presence means the rest is in place.
  std::stable_partition(staged.begin(), staged.end(),
                        [](const std::string& name) { return name != "summary.json"; });
  for (const auto& name : staged) {
    const fs::path from = staging_dir_ / name;
    if (IsIntermediate(name)) {
      fs::remove(from, ec);
      continue;
    }
    fs::rename(from, out_dir_ / name, ec);
    if (ec) {
      return kept_in_staging(
          fmt::format("cannot move '{}' into '{}': {}", name, out_dir_.string(), ec.message()));
    }
  }
  fs::remove(staging_dir_, ec);
  if (ec) {
    return IoError(
        fmt::format("cannot remove staging folder '{}': {}", staging_dir_.string(), ec.message()));
  }
  // The renames are in the folder's own entries: make them durable.
  if (lock_fd_ >= 0) ::fsync(lock_fd_);
  return OkStatus();
}

void RunFolder::Discard() {
  std::error_code ec;
  fs::remove_all(staging_dir_, ec);
  if (created_out_dir_ && fs::is_empty(out_dir_, ec)) fs::remove(out_dir_, ec);
}

}  // namespace touchline

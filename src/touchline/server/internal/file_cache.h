// A per-file cache for the analyze outputs the server reads (tracks.csv,
// pose.csv): each file is parsed once per version and shared read-only by
// every request. A version is the file's modification time and size, so
// `touchline analyze` rewriting the folder while the server runs is picked
// up on the next request.
#pragma once

#include <fmt/format.h>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>

#include "touchline/util/status.h"

namespace touchline::server::internal {

template <typename T>
class FileVersionCache {
 public:
  using Loader = std::function<Result<T>(const std::filesystem::path&)>;

  // The value built by `load` from the file's current version. Two requests
  // racing on a fresh version may both load it; the later one is kept.
  Result<std::shared_ptr<const T>> Get(const std::filesystem::path& path, const Loader& load) {
    std::error_code ec;
    const auto mtime = std::filesystem::last_write_time(path, ec);
    if (ec) return NotFound(fmt::format("{}: cannot read", path.string()));
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) return NotFound(fmt::format("{}: cannot read", path.string()));
    {
      std::lock_guard lock(mutex_);
      auto it = entries_.find(path);
      if (it != entries_.end() && it->second.mtime == mtime && it->second.size == size) {
        return it->second.value;
      }
    }
    TL_ASSIGN_OR_RETURN(T loaded, load(path));
    auto value = std::make_shared<const T>(std::move(loaded));
    std::lock_guard lock(mutex_);
    entries_[path] = Entry{mtime, size, value};
    return value;
  }

 private:
  struct Entry {
    std::filesystem::file_time_type mtime;
    std::uintmax_t size = 0;
    std::shared_ptr<const T> value;
  };
  std::mutex mutex_;
  std::map<std::filesystem::path, Entry> entries_;
};

}  // namespace touchline::server::internal

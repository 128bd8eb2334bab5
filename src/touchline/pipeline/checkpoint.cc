#include "touchline/pipeline/checkpoint.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "touchline/util/version.h"

namespace touchline {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kMagic = "touchline-checkpoint";
constexpr uint64_t kFnvOffset = 1469598103934665603ULL;
constexpr uint64_t kFnvPrime = 1099511628211ULL;

uint64_t Fnv1a(std::string_view bytes, uint64_t h = kFnvOffset) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= kFnvPrime;
  }
  return h;
}

Status WriteAll(int fd, std::string_view bytes, const fs::path& path) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      return IoError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(errno)));
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return OkStatus();
}

}  // namespace

std::string Fnv1a64Hex(std::string_view bytes) { return fmt::format("{:016x}", Fnv1a(bytes)); }

Status WriteCheckpoint(const fs::path& path, const Checkpoint& checkpoint) {
  OrderedJson manifest = checkpoint.manifest;
  manifest["state_bytes"] = checkpoint.state.size();
  manifest["state_fnv1a64"] = Fnv1a64Hex(checkpoint.state);
  const std::string head = fmt::format("{} {}\n{}\n", kMagic, kCheckpointFormat, manifest.dump());
  fs::path tmp = path;
  tmp += ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    return IoError(fmt::format("cannot create '{}': {}", tmp.string(), std::strerror(errno)));
  Status s = WriteAll(fd, head, tmp);
  if (s) s = WriteAll(fd, checkpoint.state, tmp);
  if (s && ::fsync(fd) != 0) s = IoError(fmt::format("cannot sync '{}'", tmp.string()));
  ::close(fd);
  if (!s) return s;
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    return IoError(fmt::format("cannot rename '{}' to '{}': {}", tmp.string(), path.string(),
                               std::strerror(errno)));
  }
  const int dir = ::open(path.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return OkStatus();
}

Result<Checkpoint> ReadCheckpoint(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound(fmt::format("cannot open checkpoint '{}'", path.string()));
  std::string magic, manifest_line;
  std::getline(in, magic);
  std::getline(in, manifest_line);
  const std::string expected = fmt::format("{} {}", kMagic, kCheckpointFormat);
  if (!in || !magic.starts_with(kMagic)) {
    return ParseError(fmt::format("'{}' is not a touchline checkpoint", path.string()));
  }
  if (magic != expected) {
    return ParseError(fmt::format("checkpoint '{}' has format '{}', this build reads '{}'",
                                  path.string(), magic, expected));
  }
  Checkpoint c;
  try {
    c.manifest = OrderedJson::parse(manifest_line);
  } catch (const std::exception& e) {
    return ParseError(
        fmt::format("checkpoint '{}': the manifest line is not JSON: {}", path.string(), e.what()));
  }
  std::ostringstream rest;
  rest << in.rdbuf();
  c.state = rest.str();
  const auto bytes = c.manifest.value("state_bytes", static_cast<uint64_t>(0));
  const auto hash = c.manifest.value("state_fnv1a64", std::string());
  if (bytes != c.state.size() || hash != Fnv1a64Hex(c.state)) {
    return ParseError(fmt::format(
        "checkpoint '{}' is damaged: its state holds {} bytes (hash {}), the manifest says {} "
        "(hash {})",
        path.string(), c.state.size(), Fnv1a64Hex(c.state), bytes, hash));
  }
  return c;
}

OrderedJson InputFingerprint(const std::string& path) {
  OrderedJson j;
  if (path.empty()) return nullptr;
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_regular_file(p, ec)) {
    j["path"] = fs::absolute(p, ec).lexically_normal().string();
    const uint64_t size = fs::file_size(p, ec);
    j["bytes"] = size;
    constexpr uint64_t kPart = 4 << 20;
    std::ifstream in(p, std::ios::binary);
    std::string buffer(static_cast<size_t>(std::min(size, kPart)), '\0');
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    uint64_t h = Fnv1a(buffer);
    if (size > kPart) {
      const uint64_t tail = std::min(size - kPart, kPart);
      in.seekg(static_cast<std::streamoff>(size - tail));
      buffer.assign(static_cast<size_t>(tail), '\0');
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      h = Fnv1a(buffer, h);
    }
    j["fnv1a64"] = in ? fmt::format("{:016x}", h) : std::string("unreadable");
  } else if (fs::is_directory(p, ec)) {
    j["path"] = fs::absolute(p, ec).lexically_normal().string();
    std::map<std::string, uint64_t> files;
    for (const auto& e : fs::directory_iterator(p, ec)) {
      if (e.is_regular_file(ec)) files[e.path().filename().string()] = e.file_size(ec);
    }
    std::string list;
    for (const auto& [name, size] : files) list += fmt::format("{}\t{}\n", name, size);
    j["files"] = files.size();
    j["fnv1a64"] = Fnv1a64Hex(list);
  } else {
    j["path"] = path;
  }
  return j;
}

std::string BuildIdentity() {
  std::string id = fmt::format("touchline {}", Version());
  struct stat st {};
  if (::stat("/proc/self/exe", &st) == 0) {
    id +=
        fmt::format(", executable {} bytes, modified {}.{:09d}", static_cast<long long>(st.st_size),
                    static_cast<long long>(st.st_mtim.tv_sec), st.st_mtim.tv_nsec);
  }
  return id;
}

std::vector<std::string> Differences(const OrderedJson& saved, const OrderedJson& now) {
  std::vector<std::string> out;
  for (const auto& [key, value] : now.items()) {
    if (!saved.contains(key)) {
      out.push_back(fmt::format("{}: not in the checkpoint, now {}", key, value.dump()));
    } else if (saved[key] != value) {
      out.push_back(fmt::format("{}: checkpoint {}, now {}", key, saved[key].dump(), value.dump()));
    }
  }
  for (const auto& [key, value] : saved.items()) {
    if (!now.contains(key))
      out.push_back(fmt::format("{}: checkpoint {}, now absent", key, value.dump()));
  }
  return out;
}

}  // namespace touchline

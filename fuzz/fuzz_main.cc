// The entry points of touchline_fuzz: --target=NAME selects the registered
// target (libFuzzer ignores flags that start with "--").
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include "fuzz_target.h"
#include "touchline/util/log.h"

namespace touchline::fuzz {
namespace {

std::map<std::string, FuzzFunction, std::less<>>& Registry() {
  static auto* registry = new std::map<std::string, FuzzFunction, std::less<>>();
  return *registry;
}

FuzzFunction g_selected = nullptr;

}  // namespace

FuzzTargetRegistrar::FuzzTargetRegistrar(std::string_view name, FuzzFunction function) {
  Registry().emplace(std::string(name), function);
}

const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "touchline-fuzz-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      std::perror("touchline_fuzz: mkdtemp");
      std::abort();
    }
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(ScratchDir(), ignored);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

std::filesystem::path WriteScratchFile(std::string_view name, std::string_view data) {
  std::filesystem::path path = ScratchDir() / std::string(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "touchline_fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

std::pair<std::string_view, std::string_view> SplitInput(std::string_view data,
                                                         std::string_view separator) {
  const size_t at = data.find(separator);
  if (at == std::string_view::npos) return {data, {}};
  return {data.substr(0, at), data.substr(at + separator.size())};
}

}  // namespace touchline::fuzz

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  using touchline::fuzz::Registry;
  std::string name;
  for (int i = 1; i < *argc; ++i) {
    std::string_view arg = (*argv)[i];
    if (arg.starts_with("--target=")) name = arg.substr(9);
  }
  if (const char* env = std::getenv("TOUCHLINE_FUZZ_TARGET"); name.empty() && env) name = env;
  auto it = Registry().find(name);
  if (it == Registry().end()) {
    std::fprintf(
        stderr, "touchline_fuzz: %s; targets:",
        name.empty() ? "no --target=NAME given" : ("unknown target '" + name + "'").c_str());
    for (const auto& [n, f] : Registry()) std::fprintf(stderr, " %s", n.c_str());
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  touchline::fuzz::g_selected = it->second;
  // Parsers log warnings for odd input; at fuzzing rates that is noise.
  touchline::SetLogLevel(touchline::LogLevel::kError);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  touchline::fuzz::g_selected(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}

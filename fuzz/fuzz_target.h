// libFuzzer targets (doc/testing.md "Fuzzing"). Every *_fuzz.cc in fuzz/
// registers one target under the name of its file (mot_fuzz.cc: "mot"); all
// of them are linked into one binary, touchline_fuzz, and
// `touchline_fuzz --target=NAME [libFuzzer flags] [corpus dirs]` picks one.
// One binary instead of one per target: each link of the instrumented
// libraries costs seconds of CI time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

namespace touchline::fuzz {

// Runs one input. Must not crash, leak or trip a sanitizer whatever the bytes
// are; errors are the expected outcome of most inputs.
using FuzzFunction = void (*)(std::string_view data);

struct FuzzTargetRegistrar {
  FuzzTargetRegistrar(std::string_view name, FuzzFunction function);
};

// A scratch folder of this process (created on first use, removed at exit),
// for parsers that only read from a path.
const std::filesystem::path& ScratchDir();
// Writes `data` to ScratchDir()/name and returns the path.
std::filesystem::path WriteScratchFile(std::string_view name, std::string_view data);

// Splits an input in two at the first occurrence of `separator` (the second
// part empty when there is none): targets whose parser takes two texts.
std::pair<std::string_view, std::string_view> SplitInput(std::string_view data,
                                                         std::string_view separator);

}  // namespace touchline::fuzz

#define TOUCHLINE_FUZZ_TARGET(name, function)                                                \
  static const ::touchline::fuzz::FuzzTargetRegistrar touchline_fuzz_registrar_##name(#name, \
                                                                                      function)

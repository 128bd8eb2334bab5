#include "touchline/util/paths.h"

#include <cstdlib>

namespace touchline {
namespace {

std::filesystem::path FromEnvOr(const char* name, const char* fallback) {
  const char* env = std::getenv(name);
  if (env != nullptr && *env != '\0') return std::filesystem::path(env);
  return std::filesystem::path(fallback);
}

}  // namespace

std::filesystem::path DataDir() {
  return FromEnvOr("TOUCHLINE_DATA_DIR", TOUCHLINE_DEFAULT_DATA_DIR);
}
std::filesystem::path ModelDir() {
  return FromEnvOr("TOUCHLINE_MODEL_DIR", TOUCHLINE_DEFAULT_MODEL_DIR);
}
std::filesystem::path DataPath(std::string_view relative) {
  return DataDir() / std::filesystem::path(relative);
}
std::filesystem::path ModelPath(std::string_view relative) {
  return ModelDir() / std::filesystem::path(relative);
}
std::filesystem::path ProjectModelPath(std::string_view relative) {
  return std::filesystem::path(TOUCHLINE_PROJECT_MODEL_DIR) / std::filesystem::path(relative);
}

}  // namespace touchline

// Where shared data and models are read from. Defaults to ../shared/data and
// ../shared/models beside the project root (fixed at configure time);
// TOUCHLINE_DATA_DIR / TOUCHLINE_MODEL_DIR override them at run time.
#pragma once

#include <filesystem>
#include <string_view>

namespace touchline {

std::filesystem::path DataDir();
std::filesystem::path ModelDir();
// DataDir() / relative, without checking that it exists.
std::filesystem::path DataPath(std::string_view relative);
std::filesystem::path ModelPath(std::string_view relative);
// Models trained for Touchline and committed with it (models/ in the source
// tree, fixed at configure time): <source>/models / relative.
std::filesystem::path ProjectModelPath(std::string_view relative);

}  // namespace touchline

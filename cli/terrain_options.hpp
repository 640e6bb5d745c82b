// The options of `proc terrain` (terrain_options.cpp) and its help footer.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "common.hpp"

namespace proc::cli {

struct TerrainOptions {
  std::string size = "1025";
  double roughness = 0.8;
  double amplitude = 100.0;
  double cellSize = 1.0;
  std::string seed = "0";
  std::string method = "diamond-square";
  std::string corners;
  bool wrap = false;
  std::string window;
  std::string height, normal, bump, slope, curvature, mesh;
  std::string convention = "opengl";
  std::optional<double> decimate;
  std::optional<std::int64_t> triangles;
  int precision = -1;
  std::string heightRange;
  double heightScale = 1.0;
  int bits = 16;
  CLI::Option* bitsOption = nullptr;  ///< given: EXR outputs are half (16) or float (32)
  bool rawFlip = false;
  bool analyze = false;
  CommonOptions common;
};

extern const char* const kTerrainFooter;
void addTerrainOptions(CLI::App& cmd, TerrainOptions& o);

}  // namespace proc::cli

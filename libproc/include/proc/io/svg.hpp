// SVG line drawings of planar turtle output (the XY plane, y up; SVG's y is
// flipped). Strokes have round caps and joins; polygons are filled.
#pragma once

#include <string>
#include <vector>

#include "proc/core/types.hpp"
#include "proc/io/image.hpp"

namespace proc::io {

struct SvgPath {
  std::vector<dvec2> points;
  double width = 0;   ///< stroke width in drawing units; 0 = the hairline
  vec3 color{0.0f};   ///< sRGB 0 … 1
  bool filled = false;  ///< a closed, filled polygon without stroke
};

struct SvgOptions {
  double hairline = 0;       ///< stroke width for width-0 paths; 0 = 1/800 of the larger extent
  double margin = 0.02;      ///< relative to the larger extent
  double pixels = 1024;      ///< nominal width/height of the larger side
  vec3 background{1.0f};     ///< sRGB; drawn as a full rectangle
};

/// Writes `paths` atomically; metadata goes into a <metadata> element as
/// key="value" attributes. Error(kInput) if a coordinate is not finite.
void writeSvg(const std::string& path, const std::vector<SvgPath>& paths, const SvgOptions& options = {},
              const Metadata& metadata = {});

}  // namespace proc::io

// SVG line drawings of planar turtle output (the XY plane, y up; SVG's y is
// flipped). Strokes have round caps and joins; polygons are filled.
#pragma once

#include <string>
#include <vector>

#include "proc/core/types.hpp"
#include "proc/io/image.hpp"
#include "proc/mesh/path2d.hpp"

namespace proc::io {

using SvgPath = mesh::Path2D;

struct SvgOptions {
  double hairline = 0;    ///< stroke width for width-0 paths; 0 = 1/800 of the larger extent
  double margin = 0.02;   ///< relative to the larger extent
  double pixels = 1024;   ///< nominal width/height of the larger side
  vec3 background{1.0f};  ///< sRGB; drawn as a full rectangle
};

/// Writes `paths` atomically (into `outputs` if given, else committed at
/// once); metadata goes into a <metadata> element as key="value" attributes.
/// Error(kInput) if a coordinate is not finite, Error(kIo) on write failure.
void writeSvg(const std::string& path, const std::vector<SvgPath>& paths, const SvgOptions& options = {},
              const Metadata& metadata = {}, OutputSet* outputs = nullptr);

}  // namespace proc::io

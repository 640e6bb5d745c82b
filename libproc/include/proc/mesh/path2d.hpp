// A path of a 2D line drawing: an open polyline with a stroke width and a
// colour, or a closed filled polygon. What planar generators draw (turtle
// drawings, geometric fractals, coastlines) and what io::writeSvg writes.
#pragma once

#include <vector>

#include "proc/core/types.hpp"

namespace proc::mesh {

struct Path2D {
  std::vector<dvec2> points;
  double width = 0;     ///< stroke width in drawing units; 0 = the hairline
  vec3 color{0.0f};     ///< sRGB 0 … 1
  bool filled = false;  ///< a closed, filled polygon (counter-clockwise) without stroke
};

}  // namespace proc::mesh

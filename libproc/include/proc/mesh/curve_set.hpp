// CurveSet: polyline segments with a radius per point and a material per
// segment — an L-system skeleton. The renderer draws it as round linear
// curves; the mesher turns it into generalized cylinders.
//
// Segment s joins points[segmentStart[s]] and points[segmentStart[s] + 1]
// (Embree's linear-curve index layout). Points are relative to origin.
#pragma once

#include <cstdint>
#include <vector>

#include "proc/core/types.hpp"

namespace proc::mesh {

struct CurveSet {
  dvec3 origin{0.0, 0.0, 0.0};
  std::vector<vec3> points;
  std::vector<float> radii;                 ///< one per point
  std::vector<std::uint32_t> segmentStart;  ///< one per segment
  std::vector<std::uint32_t> materialIds;   ///< empty or one per segment
  /// Empty or one per segment: the segment whose end this one starts from
  /// (the turtle knows; a tube may continue it), or kNoParent.
  std::vector<std::uint32_t> parents;
  static constexpr std::uint32_t kNoParent = 0xFFFFFFFFu;

  std::size_t segmentCount() const { return segmentStart.size(); }
};

}  // namespace proc::mesh

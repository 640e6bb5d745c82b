// Generalized cylinders around a CurveSet skeleton: the branch meshes of
// plants.
//
// Segments that continue one another form a tube: where a segment starts at
// the end of its parent (CurveSet::parents; without them, of the first
// segment ending at the same position) with the same radius, the straightest such
// continuation (turning by less than 100°) carries the tube on; other
// segments from that point start tubes of their own — the branches, whose
// open bases sit inside the parent. Each tube has one ring of `sides`
// vertices per point, so the joints along it are shared rings: no holes, and
// each tube is a manifold open cylinder. At a joint the ring lies in the
// plane bisecting the two segments and is stretched by 1/cos(θ/2) across the
// bend (a mitre), so that it lies on both cylinders; the stretch is capped at
// 2 (θ = 120°). Ring frames are carried along by the double-reflection
// rotation-minimising frame (also spelled rotation-minimizing frame,
// RMF: Wang, Jüttler, Zheng & Liu, "Computation of Rotation Minimizing
// Frames", ACM TOG 2008), so tubes do not twist. A
// radius per point tapers the tube linearly between rings. UVs: u runs
// around (0 … 1, the seam duplicated), v along the arc length in units of
// the tube's first circumference. Triangles face outwards, counter-clockwise.
#pragma once

#include <cstdint>
#include <vector>

#include "proc/core/stats.hpp"
#include "proc/mesh/curve_set.hpp"
#include "proc/mesh/tri_mesh.hpp"

namespace proc::mesh {

struct BranchMeshOptions {
  int sides = 8;  ///< 3 … 256
};

/// Bytes branchMesh allocates (for the memory check); throws Error(kInput)
/// for a mesh needing more than 2^32 − 1 vertices.
std::uint64_t branchMeshBytes(const CurveSet& skeleton, const BranchMeshOptions& options);

/// The tubes; material of each triangle = its segment's material id (the
/// mesh gets max id + 1 default materials). Segments of zero length, zero or
/// non-finite radius are skipped (Stats "skipped_degenerate"). If
/// `triangleSegment` is given it receives each triangle's segment index.
/// Stats: time "branch mesh", counts "tubes", "triangles".
TriMesh branchMesh(const CurveSet& skeleton, const BranchMeshOptions& options = {}, Stats* stats = nullptr,
                   std::vector<std::uint32_t>* triangleSegment = nullptr);

/// Largest distance of the tube surface from the ideal cylinder (or cone, for
/// tapering radii) of each triangle's segment, relative to the radius there:
/// measured at every triangle's edge midpoints and centroid, against the
/// segment's axis line. For straight tubes it is 1 − cos(π / sides).
double cylinderError(const CurveSet& skeleton, const TriMesh& tubes,
                     const std::vector<std::uint32_t>& triangleSegment);

}  // namespace proc::mesh

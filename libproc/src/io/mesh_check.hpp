// Checks on the bytes of an OBJ, STL, OFF or PLY file before OpenMesh reads
// them. OpenMesh's readers are lenient: they skip what they cannot parse (a
// vertex with two coordinates, a face naming vertex 99 of 3), loop over the
// triangle count a binary STL claims however short the file is, reserve what
// a header claims, and follow an OBJ's `mtllib` to any path. These checks make
// every such file an input error (`file:line:col` where there are lines) and
// say what OpenMesh must then deliver.
#pragma once

#include "proc/core/progress.hpp"

#include <cstdint>
#include <string>

namespace proc::io::detail {

struct MeshExpectation {
  std::uint64_t faces = 0;     ///< faces the file declares (OFF, PLY, STL) or holds (OBJ)
  std::uint64_t vertices = 0;  ///< vertices it declares (OFF, PLY; at least this many are read)
  bool exactFaces = false;     ///< OpenMesh must deliver exactly `faces` faces
  bool binary = false;         ///< STL: binary (OpenMesh's stream reader must be told)
};

/// OBJ: every `v` has x y z as finite numbers, every `vt`/`vn` finite numbers,
/// every `f` at least 3 vertices whose indices (1-based, or negative =
/// relative) are in range, also for its `/vt/vn` parts; at least one face.
/// `mtllib` and `usemtl` lines are turned into comments in `text` (same
/// length): material files are never opened, OBJ materials are not read.
MeshExpectation checkObj(std::string& text, const std::string& path, ProgressSink* progress = nullptr);

/// STL: binary when the size is 84 + 50 × the triangle count at byte 80
/// (what OpenMesh decides too), its coordinates finite; otherwise ASCII,
/// which must start with `solid`, end with `endsolid` and have finite
/// `vertex` lines. A file that is neither is a truncated binary STL.
MeshExpectation checkStl(const std::string& bytes, const std::string& path);

/// OFF (ASCII; [ST][C][N]OFF): the counts line, then as many vertex lines of
/// finite numbers and face lines `n i0 … i(n-1)` (n >= 3, indices in range)
/// as it declares. Binary OFF is refused.
MeshExpectation checkOff(const std::string& text, const std::string& path);

/// PLY: the header (format, elements, properties, end_header), and the
/// element counts against what the body's size can hold.
MeshExpectation checkPly(const std::string& bytes, const std::string& path);

}  // namespace proc::io::detail

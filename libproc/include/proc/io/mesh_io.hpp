// Mesh files. OBJ (with MTL when there are materials), binary PLY (with
// vertex colours when present), binary STL and OFF are written by our own
// writers straight from the TriMesh arrays, formatted in parallel chunks;
// they are read back through OpenMesh's readers. glTF 2.0 binary (.glb: Y up,
// metres, materials, the origin as the node translation, metadata in
// asset.extras) goes through tinygltf. Numbers in the text formats (OBJ, OFF,
// MTL) are by default the shortest that read back exactly (std::to_chars):
// a world position (origin + the float offset) as a float where that double
// is a float, else as a double, so coordinates at 1e6 survive a round trip;
// normals and UVs as floats. MeshWriteOptions::precision asks for fixed
// notation instead. Binary PLY and STL store float32 world positions.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "proc/io/image.hpp"
#include "proc/mesh/tri_mesh.hpp"

namespace proc::io {

enum class MeshFormat { kObj, kPly, kStl, kOff, kGlb };

/// By extension: .obj, .ply, .stl, .off, .glb (case-insensitive).
std::optional<MeshFormat> meshFormatFromPath(const std::string& path);
std::string_view meshExtensions();

/// Size in bytes of the GLB writeMesh would produce.
std::uint64_t glbBytes(std::uint64_t vertices, std::uint64_t triangles, bool normals, bool uvs, bool colors);
/// Throws Error(kInput) if that size exceeds the 4 GiB a GLB can hold (its
/// length field is 32-bit). Call before generating the mesh.
void checkGlbSize(std::uint64_t vertices, std::uint64_t triangles, bool normals, bool uvs, bool colors);

/// Bytes writeMesh allocates beyond the mesh itself, for estimates made
/// before the mesh exists: GLB twice glbBytes (the binary chunk, and
/// tinygltf's copy of it as it writes) plus the indices grouped by material
/// (12 bytes a triangle) and the flipped UVs (8 a vertex); OBJ, PLY, STL
/// and OFF the formatted chunks in flight (at most 2 per thread, 16 in all,
/// of 16384 vertices or triangles: 256 bytes an item in the shortest form,
/// more with a large precision) plus 1 MiB.
std::uint64_t meshWriteBytes(MeshFormat format, std::uint64_t vertices, std::uint64_t triangles, bool normals,
                             bool uvs, bool colors);

struct MeshWriteOptions {
  /// Digits after the decimal point of every number in OBJ, OFF and MTL
  /// (std::chars_format::fixed), 0 … 17; -1 (the default): the shortest form
  /// that reads back to the same value. Binary formats ignore it.
  int precision = -1;
};

struct MeshWriteResult {
  std::uint64_t bytes = 0;  ///< all files written (an OBJ and its MTL)
  double seconds = 0.0;     ///< formatting and writing, before the commit's fsync
  /// With a precision: the largest |written − world| of a position coordinate
  /// (world units, at most 0.5·10^-precision plus the double's own rounding);
  /// 0 in the shortest form, which reads back exactly.
  double rounding = 0.0;
};

/// Writes atomically, every write checked (an OBJ with materials and its
/// .mtl together): into `outputs` if given, else committed at once. Throws
/// Error(kUsage) for an unknown extension, Error(kInput) for a GLB over 4 GiB
/// or when the mesh plus meshWriteBytes exceed the memory limit (before
/// anything is written), Error(kIo) on failure (e.g. a full disk), and
/// Error(kUsage) for a precision outside -1 … 17. The text and binary
/// formats are formatted on TBB (the caller's withThreads arena) in chunks
/// of 16384 items, written in order as they are ready, a bounded number in
/// memory at once: the bytes are the same for any thread count. `result`,
/// if given, receives the bytes, time and rounding of the write.
void writeMesh(const std::string& path, const mesh::TriMesh& mesh, const Metadata& metadata = {},
               ProgressSink* progress = nullptr, OutputSet* outputs = nullptr,
               const MeshWriteOptions& options = {}, MeshWriteResult* result = nullptr);

/// Reads OBJ/PLY/STL/OFF through OpenMesh (positions, and normals, UVs and
/// colours where the file has them), GLB through tinygltf. The file is opened
/// as a proc::InputFile (a regular file, its size within the memory limit)
/// and checked before OpenMesh parses it; OpenMesh reads from memory and
/// opens no file itself, so an OBJ's `mtllib` is not followed and OBJ
/// materials are not read. Every malformed file is Error(kInput), naming the
/// file (and line:col where there are lines): empty, truncated, a binary STL
/// whose triangle count does not match its size, indices out of range,
/// coordinates that are not finite (also once converted to float), no faces
/// (a text file named .obj). Positions are relative to the origin (the
/// centre of the bounds) for OpenMesh's formats. `metadata`, if given,
/// receives a GLB's asset.generator and the string values of asset.extras
/// (what writeMesh wrote there); the other formats carry none. `progress`
/// sees stage "read mesh" as OpenMesh consumes the bytes.
mesh::TriMesh readMesh(const std::string& path, Metadata* metadata = nullptr,
                       ProgressSink* progress = nullptr);

}  // namespace proc::io

#include "proc/io/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

// GCC 12 reports a false -Wmaybe-uninitialized inside OpenMesh's property
// vectors (instantiated here); the warning is in the library's template.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <tiny_gltf.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <glm/geometric.hpp>

#include "mesh_check.hpp"
#include "mesh_write.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/input_file.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"
#include "proc/core/utf8.hpp"
#include "proc/io/atomic_file.hpp"
#include "proc/io/fd_stream.hpp"
#include "proc/io/output_set.hpp"

namespace proc::io {

namespace fs = std::filesystem;
using mesh::TriMesh;

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// OpenMesh logs "[OBJWriter] : write file" to stdout, which is for data:
// silence its log and info streams (errors still reach stderr).
void quietOpenMesh() {
  static const bool once = [] {
    omlog().disable();
    omout().disable();
    return true;
  }();
  (void)once;
}

// ---- glTF binary --------------------------------------------------------------

constexpr std::uint64_t kGlbJsonAllowance = 64 * 1024;

std::uint64_t pad4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

int addView(tinygltf::Model& model, std::vector<unsigned char>& bin, const void* data, std::size_t bytes,
            int target) {
  const std::size_t offset = bin.size();
  bin.resize(pad4(offset + bytes));
  std::memcpy(bin.data() + offset, data, bytes);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bytes;
  view.target = target;
  model.bufferViews.push_back(view);
  return int(model.bufferViews.size() - 1);
}

int addAccessor(tinygltf::Model& model, int view, int componentType, std::size_t count, int type,
                bool normalized = false) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = componentType;
  a.count = count;
  a.type = type;
  a.normalized = normalized;
  model.accessors.push_back(a);
  return int(model.accessors.size() - 1);
}

void writeGlb(const std::string& path, const TriMesh& m, const Metadata& metadata, OutputSet& set) {
  checkGlbSize(m.vertexCount(), m.triangleCount(), !m.normals.empty(), !m.uvs.empty(), !m.colors.empty());
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = cat("libproc ", kVersion);  // (compression is an image setting, not metadata)
  tinygltf::Value::Object extras;
  for (const auto& [k, v] : metadata)
    if (k != "compression") extras[validUtf8(k)] = tinygltf::Value(validUtf8(v));  // JSON needs UTF-8
  if (!extras.empty()) model.asset.extras = tinygltf::Value(extras);

  std::vector<unsigned char> bin;
  bin.reserve(
      glbBytes(m.vertexCount(), m.triangleCount(), !m.normals.empty(), !m.uvs.empty(), !m.colors.empty()));
  tinygltf::Primitive base;
  base.mode = TINYGLTF_MODE_TRIANGLES;
  {
    const int view = addView(model, bin, m.positions.data(), m.positions.size() * sizeof(vec3),
                             TINYGLTF_TARGET_ARRAY_BUFFER);
    const int acc =
        addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, m.vertexCount(), TINYGLTF_TYPE_VEC3);
    const auto [lo, hi] = mesh::localBounds(m);
    model.accessors[acc].minValues = {lo.x, lo.y, lo.z};
    model.accessors[acc].maxValues = {hi.x, hi.y, hi.z};
    base.attributes["POSITION"] = acc;
  }
  if (!m.normals.empty()) {
    const int view =
        addView(model, bin, m.normals.data(), m.normals.size() * sizeof(vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
    base.attributes["NORMAL"] =
        addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, m.vertexCount(), TINYGLTF_TYPE_VEC3);
  }
  if (!m.uvs.empty()) {
    // glTF puts v = 0 at the image top; ours is OpenGL's (v = 0 at the bottom).
    std::vector<vec2> uv(m.uvs);
    for (auto& t : uv) t.y = 1.0f - t.y;
    const int view = addView(model, bin, uv.data(), uv.size() * sizeof(vec2), TINYGLTF_TARGET_ARRAY_BUFFER);
    base.attributes["TEXCOORD_0"] =
        addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, m.vertexCount(), TINYGLTF_TYPE_VEC2);
  }
  if (!m.colors.empty()) {
    const int view =
        addView(model, bin, m.colors.data(), m.colors.size() * sizeof(u8vec4), TINYGLTF_TARGET_ARRAY_BUFFER);
    base.attributes["COLOR_0"] = addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                             m.vertexCount(), TINYGLTF_TYPE_VEC4, true);
  }

  // One primitive per material (triangles grouped by material id).
  std::vector<mesh::Material> materials = m.materials;
  if (materials.empty()) materials.push_back(mesh::Material{});
  std::vector<std::vector<std::uint32_t>> groups(materials.size());
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const std::size_t id = m.materialIds.empty() ? 0 : m.materialIds[t];
    groups[id].insert(groups[id].end(), m.indices.begin() + std::ptrdiff_t(3 * t),
                      m.indices.begin() + std::ptrdiff_t(3 * t + 3));
  }
  tinygltf::Mesh gm;
  for (std::size_t id = 0; id < materials.size(); ++id) {
    if (groups[id].empty() && !(id == 0 && m.triangleCount() == 0)) continue;
    tinygltf::Material mat;
    mat.name = materials[id].name;
    const vec3 d = materials[id].diffuse;
    mat.pbrMetallicRoughness.baseColorFactor = {d.r, d.g, d.b, materials[id].opacity};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    // Phong exponent → roughness (Walter et al.'s Beckmann mapping α² = 2 / (n + 2)).
    mat.pbrMetallicRoughness.roughnessFactor =
        std::clamp(std::sqrt(std::sqrt(2.0 / (materials[id].shininess + 2.0))), 0.0, 1.0);
    if (materials[id].opacity < 1.0f) mat.alphaMode = "BLEND";
    model.materials.push_back(mat);
    tinygltf::Primitive prim = base;
    prim.material = int(model.materials.size() - 1);
    const int view = addView(model, bin, groups[id].data(), groups[id].size() * sizeof(std::uint32_t),
                             TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    prim.indices = addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, groups[id].size(),
                               TINYGLTF_TYPE_SCALAR);
    gm.primitives.push_back(prim);
  }
  model.meshes.push_back(gm);

  tinygltf::Buffer buffer;
  buffer.data = std::move(bin);
  model.buffers.push_back(std::move(buffer));
  tinygltf::Node node;
  node.mesh = 0;
  node.name = fs::path(path).stem().string();
  if (m.origin != dvec3(0.0)) node.translation = {m.origin.x, m.origin.y, m.origin.z};
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  FdOStream out(set.add(path, TempAccess::kDescriptor).fd(), path);
  tinygltf::TinyGLTF writer;
  const bool ok = writer.WriteGltfSceneToStream(&model, out, false, true);
  out.check();
  if (!ok) throwIo(path, ": cannot write GLB");
}

// tinygltf converts `extras` to its Value type recursively: deeper JSON
// would overflow the stack before we see the model. glTF itself nests about
// six levels.
constexpr int kMaxGlbJsonNesting = 64;

void checkGlbJsonNesting(const std::string& path, const std::vector<unsigned char>& file) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, file.data() + at, 4);
    return v;
  };
  if (file.size() < 20 || std::memcmp(file.data(), "glTF", 4) != 0) return;  // tinygltf reports it
  const std::size_t end = std::min<std::uint64_t>(file.size(), 20 + std::uint64_t(u32(12)));
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 20; i < end; ++i) {
    const unsigned char c = file[i];
    if (inString) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxGlbJsonNesting)
        throwInput(path, ": JSON nested deeper than ", kMaxGlbJsonNesting, " levels (at byte ", i, ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// Validated views of a GLB's accessors: every index, type, count, offset and
// stride is checked (overflow-safe) before a byte is read.
class GlbReader {
 public:
  GlbReader(const std::string& path, const tinygltf::Model& model) : path_(path), model_(model) {}

  struct View {
    const unsigned char* data = nullptr;
    std::size_t count = 0, stride = 0, elementSize = 0;
    int componentType = 0;
    const unsigned char* at(std::size_t i) const { return data + i * stride; }
  };

  /// The accessor `index` as `type` (TINYGLTF_TYPE_*) of one of `componentTypes`.
  View accessor(int index, const char* role, int type, std::initializer_list<int> componentTypes) const {
    if (index < 0 || std::size_t(index) >= model_.accessors.size())
      throwInput(path_, ": ", role, " names accessor ", index, ", but the file has ",
                 model_.accessors.size());
    const tinygltf::Accessor& a = model_.accessors[std::size_t(index)];
    auto fail = [&](const auto&... m) { throwInput(path_, ": accessor ", index, " (", role, "): ", m...); };
    if (a.type != type)
      fail("type ", a.type, ", expected ",
           type == TINYGLTF_TYPE_SCALAR ? "SCALAR"
           : type == TINYGLTF_TYPE_VEC2 ? "VEC2"
                                        : "VEC3");
    if (std::find(componentTypes.begin(), componentTypes.end(), a.componentType) == componentTypes.end())
      fail("componentType ", a.componentType, " is not supported here");
    if (a.sparse.isSparse) fail("sparse accessors are not supported");
    if (a.bufferView < 0 || std::size_t(a.bufferView) >= model_.bufferViews.size())
      fail("bufferView ", a.bufferView, " out of range (the file has ", model_.bufferViews.size(), ")");
    const tinygltf::BufferView& v = model_.bufferViews[std::size_t(a.bufferView)];
    if (v.buffer < 0 || std::size_t(v.buffer) >= model_.buffers.size())
      fail("bufferView ", a.bufferView, " names buffer ", v.buffer, " out of range");
    const std::vector<unsigned char>& buffer = model_.buffers[std::size_t(v.buffer)].data;
    View out;
    out.componentType = a.componentType;
    out.count = a.count;
    const int components = tinygltf::GetNumComponentsInType(std::uint32_t(a.type));
    const int componentSize = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
    PROC_CHECK(components > 0 && componentSize > 0);  // type and componentType were checked above
    out.elementSize = std::size_t(components) * std::size_t(componentSize);
    out.stride = v.byteStride == 0 ? out.elementSize : v.byteStride;
    if (out.stride < out.elementSize)
      fail("byteStride ", v.byteStride, " of bufferView ", a.bufferView, " is below the element size ",
           out.elementSize);
    // The view inside the buffer, then the accessor inside the view.
    std::uint64_t viewEnd = 0, last = 0, span = 0, accessorEnd = 0;
    if (__builtin_add_overflow(std::uint64_t(v.byteOffset), std::uint64_t(v.byteLength), &viewEnd) ||
        viewEnd > buffer.size())
      fail("bufferView ", a.bufferView, " (byteOffset ", v.byteOffset, ", byteLength ", v.byteLength,
           ") exceeds buffer ", v.buffer, " of ", buffer.size(), " bytes");
    if (out.count > 0 &&
        (__builtin_mul_overflow(std::uint64_t(out.count - 1), std::uint64_t(out.stride), &last) ||
         __builtin_add_overflow(last, std::uint64_t(out.elementSize), &span) ||
         __builtin_add_overflow(span, std::uint64_t(a.byteOffset), &accessorEnd) ||
         accessorEnd > v.byteLength))
      fail("count ", out.count, " at byteOffset ", a.byteOffset, " exceeds bufferView ", a.bufferView, " of ",
           v.byteLength, " bytes");
    if (out.count == 0 && a.byteOffset > v.byteLength)
      fail("byteOffset ", a.byteOffset, " exceeds bufferView ", a.bufferView, " of ", v.byteLength, " bytes");
    out.data = buffer.data() + v.byteOffset + a.byteOffset;
    return out;
  }

  std::size_t meshIndex(int mesh) const {
    if (std::size_t(mesh) >= model_.meshes.size())
      throwInput(path_, ": a node names mesh ", mesh, ", but the file has ", model_.meshes.size());
    return std::size_t(mesh);
  }

 private:
  const std::string& path_;
  const tinygltf::Model& model_;
};

template <class T>
T load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // views need not be aligned
  return v;
}

vec3 loadVec3(const unsigned char* p) { return {load<float>(p), load<float>(p + 4), load<float>(p + 8)}; }

TriMesh readGlb(const std::string& path, Metadata* metadata) {
  std::vector<unsigned char> file;
  {
    InputFile in(path);
    const std::uint64_t size = in.size();
    // The GLB header's length field is 32 bits; tinygltf takes an unsigned size.
    if (size > std::numeric_limits<std::uint32_t>::max())
      throwInput(path, ": ", size, " bytes is larger than a GLB can be (4 GiB)");
    checkMemory(mulSat(size, 3), cat("reading ", path));  // the bytes, their copy, tinygltf's buffer
    const std::string bytes = in.readAll();
    file.assign(bytes.begin(), bytes.end());
  }
  checkGlbJsonNesting(path, file);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const std::string baseDir = fs::path(path).parent_path().string();
  if (!loader.LoadBinaryFromMemory(&model, &err, &warn, file.data(), unsigned(file.size()), baseDir))
    throwInput(path, ": cannot read GLB: ", err);
  file = {};
  if (metadata) {
    if (!model.asset.generator.empty()) metadata->emplace_back("asset.generator", model.asset.generator);
    if (model.asset.extras.IsObject())
      for (const std::string& key : model.asset.extras.Keys())
        if (const tinygltf::Value& v = model.asset.extras.Get(key); v.IsString())
          metadata->emplace_back(key, v.Get<std::string>());
  }
  const GlbReader reader(path, model);
  constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
  TriMesh out;
  std::map<int, std::uint32_t> loadedVertices;  // POSITION accessor → first vertex
  std::map<int, std::size_t> vertexCounts;
  for (const auto& node : model.nodes) {
    if (node.mesh < 0) continue;
    if (node.translation.size() == 3)
      out.origin = dvec3(node.translation[0], node.translation[1], node.translation[2]);
    for (const auto& prim : model.meshes[reader.meshIndex(node.mesh)].primitives) {
      if (!prim.attributes.count("POSITION")) continue;
      if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES)
        throwInput(path, ": primitive mode ", prim.mode, " is not supported (triangles only)");
      // Our primitives share one vertex array (one accessor): load it once.
      const int posAccessor = prim.attributes.at("POSITION");
      if (!loadedVertices.count(posAccessor)) {
        const auto pos = reader.accessor(posAccessor, "POSITION", TINYGLTF_TYPE_VEC3, {kFloat});
        if (out.positions.size() + pos.count > std::numeric_limits<std::uint32_t>::max())
          throwInput(path, ": accessor ", posAccessor, " (POSITION): more than 2^32 - 1 vertices in all");
        std::optional<GlbReader::View> normals, uvs;
        if (prim.attributes.count("NORMAL"))
          normals = reader.accessor(prim.attributes.at("NORMAL"), "NORMAL", TINYGLTF_TYPE_VEC3, {kFloat});
        if (prim.attributes.count("TEXCOORD_0"))
          uvs = reader.accessor(prim.attributes.at("TEXCOORD_0"), "TEXCOORD_0", TINYGLTF_TYPE_VEC2, {kFloat});
        for (const auto& [name, view] : {std::pair{"NORMAL", normals}, std::pair{"TEXCOORD_0", uvs}})
          if (view && view->count != pos.count)
            throwInput(path, ": accessor ", prim.attributes.at(name), " (", name, "): count ", view->count,
                       ", but POSITION has ", pos.count);
        const std::uint64_t perVertex =
            sizeof(vec3) + (normals ? sizeof(vec3) : 0) + (uvs ? sizeof(vec2) : 0);
        checkMemory(mulSat(out.positions.size() + pos.count, perVertex), cat("the vertices of ", path));
        loadedVertices[posAccessor] = std::uint32_t(out.positions.size());
        vertexCounts[posAccessor] = pos.count;
        out.positions.reserve(out.positions.size() + pos.count);
        for (std::size_t i = 0; i < pos.count; ++i) out.positions.push_back(loadVec3(pos.at(i)));
        if (normals) {
          if (out.normals.size() + pos.count != out.positions.size())
            throwInput(path, ": NORMAL is on some primitives and not on others");
          for (std::size_t i = 0; i < normals->count; ++i) out.normals.push_back(loadVec3(normals->at(i)));
        }
        if (uvs) {
          if (out.uvs.size() + pos.count != out.positions.size())
            throwInput(path, ": TEXCOORD_0 is on some primitives and not on others");
          for (std::size_t i = 0; i < uvs->count; ++i)
            out.uvs.emplace_back(load<float>(uvs->at(i)), 1.0f - load<float>(uvs->at(i) + 4));
        }
      }
      const std::uint32_t first = loadedVertices[posAccessor];
      const std::size_t vertices = vertexCounts[posAccessor];
      if (prim.indices < 0) continue;
      const auto ix =
          reader.accessor(prim.indices, "indices", TINYGLTF_TYPE_SCALAR,
                          {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                           TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
      if (ix.count % 3 != 0)
        throwInput(path, ": accessor ", prim.indices, " (indices): count ", ix.count,
                   " is not a multiple of 3 (triangles)");
      checkMemory(mulSat(out.indices.size() + ix.count, sizeof(std::uint32_t)),
                  cat("the triangles of ", path));
      out.indices.reserve(out.indices.size() + ix.count);
      for (std::size_t i = 0; i < ix.count; ++i) {
        const unsigned char* p = ix.at(i);
        const std::uint32_t idx =
            ix.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT     ? load<std::uint32_t>(p)
            : ix.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? load<std::uint16_t>(p)
                                                                         : *p;
        if (idx >= vertices)
          throwInput(path, ": accessor ", prim.indices, " (indices): index ", idx, " at ", i,
                     " is out of range (POSITION has ", vertices, " vertices)");
        out.indices.push_back(first + idx);
      }
    }
    break;  // one node: what writeMesh produces
  }
  if (!out.normals.empty() && out.normals.size() != out.positions.size())
    throwInput(path, ": NORMAL is on some primitives and not on others");
  if (!out.uvs.empty() && out.uvs.size() != out.positions.size())
    throwInput(path, ": TEXCOORD_0 is on some primitives and not on others");
  return out;
}

struct ReadTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3f;
};
using ReadMesh = OpenMesh::PolyMesh_ArrayKernelT<ReadTraits>;

// OpenMesh's readers report on omerr (stderr) and its IO manager and
// readers are shared singletons: one read at a time, its messages captured.
std::mutex g_openMeshRead;

// The file's bytes as a stream that OpenMesh reads in 1 MiB windows, each
// window a progress step (OpenMesh itself has no progress hook, and parsing
// a 200 MB OBJ takes seconds). Bytes read again after a seek back count
// again: OpenMesh reads an OBJ twice (a count, then the data). Seeks are
// absolute within the bytes.
class ProgressStreamBuf : public std::streambuf {
 public:
  ProgressStreamBuf(const std::string& bytes, Progress* progress) : bytes_(bytes), progress_(progress) {
    window(0);
  }
  ~ProgressStreamBuf() override {
    // A reader that stops at its last element never asks past the end.
    if (progress_ && std::size_t(gptr() - base()) > start_)
      progress_->advance(std::int64_t(std::size_t(gptr() - base()) - start_));
  }
  ProgressStreamBuf(const ProgressStreamBuf&) = delete;
  ProgressStreamBuf& operator=(const ProgressStreamBuf&) = delete;

 protected:
  int_type underflow() override {
    const std::size_t at = std::size_t(gptr() - base());
    if (at >= bytes_.size()) {
      window(at);  // counts the last window's bytes
      return traits_type::eof();
    }
    window(at);
    return traits_type::to_int_type(*gptr());
  }
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override {
    const off_type from = dir == std::ios_base::beg   ? 0
                          : dir == std::ios_base::cur ? off_type(gptr() - base())
                                                      : off_type(bytes_.size());
    return seekpos(pos_type(from + off), which);
  }
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override {
    if (!(which & std::ios_base::in) || off_type(pos) < 0 || std::size_t(off_type(pos)) > bytes_.size())
      return pos_type(off_type(-1));
    window(std::size_t(off_type(pos)));
    return pos;
  }
  std::streamsize showmanyc() override {
    return std::streamsize(bytes_.size() - std::size_t(gptr() - base()));
  }

 private:
  static constexpr std::size_t kWindow = std::size_t(1) << 20;
  char* base() const { return const_cast<char*>(bytes_.data()); }
  void window(std::size_t at) {
    // What the last window gave up to here counts as read.
    if (progress_ && gptr() && std::size_t(gptr() - base()) > start_)
      progress_->advance(std::int64_t(std::size_t(gptr() - base()) - start_));
    const std::size_t end = std::min(bytes_.size(), (at / kWindow + 1) * kWindow);
    setg(base(), base() + at, base() + end);
    start_ = at;
  }
  const std::string& bytes_;
  Progress* progress_;
  std::size_t start_ = 0;  ///< where the current window's reading began
};

TriMesh readWithOpenMesh(const std::string& path, MeshFormat format, ProgressSink* sink) {
  quietOpenMesh();
  // The bytes come through InputFile and are checked before OpenMesh sees
  // them; OpenMesh reads a stream, so it opens no file of its own (an OBJ's
  // mtllib lines are made comments by checkObj).
  std::string bytes = readInputFile(path);
  detail::MeshExpectation expect;
  std::string ext;
  switch (format) {
    case MeshFormat::kObj: expect = detail::checkObj(bytes, path, sink), ext = "obj"; break;
    case MeshFormat::kStl: expect = detail::checkStl(bytes, path), ext = "stl"; break;
    case MeshFormat::kOff: expect = detail::checkOff(bytes, path), ext = "off"; break;
    default: expect = detail::checkPly(bytes, path), ext = "ply"; break;
  }
  ReadMesh om;
  om.request_vertex_normals();
  om.request_vertex_texcoords2D();
  om.request_vertex_colors();
  OpenMesh::IO::Options opt;
  opt += OpenMesh::IO::Options::VertexNormal;
  opt += OpenMesh::IO::Options::VertexTexCoord;
  opt += OpenMesh::IO::Options::VertexColor;
  if (expect.binary) opt += OpenMesh::IO::Options::Binary;
  std::ostringstream messages;
  bool ok = false;
  {
    const std::lock_guard<std::mutex> lock(g_openMeshRead);
    Progress progress(sink, "read mesh", std::int64_t(bytes.size()) * (format == MeshFormat::kObj ? 2 : 1));
    ProgressStreamBuf buffer(bytes, &progress);
    std::istream in(&buffer);
    // omerr's buffer swapped for ours while it reads. (Not disconnect and
    // connect: OpenMesh's disconnect drops a target without freeing it,
    // 16 bytes lost on every read; fuzz_mesh found it.)
    struct Capture {
      std::streambuf* old;
      explicit Capture(std::ostringstream& to) : old(omerr().rdbuf(to.rdbuf())) {}
      ~Capture() { omerr().rdbuf(old); }
    } capture(messages);
    ok = OpenMesh::IO::read_mesh(om, in, ext, opt);
  }
  std::string said = messages.str();
  said = said.substr(0, said.find('\n'));
  const std::string why = said.empty() ? "" : cat(" (OpenMesh: ", said, ")");
  if (!ok) throwInput(path, ": cannot read ", ext, why);
  if (expect.exactFaces && om.n_faces() != expect.faces)
    throwInput(path, ": ", om.n_faces(), " of the ", expect.faces, " faces it declares could be read", why);
  if (om.n_faces() == 0) throwInput(path, ": no faces", why);
  if (om.n_vertices() < expect.vertices)
    throwInput(path, ": ", om.n_vertices(), " of the ", expect.vertices,
               " vertices it declares could be read", why);
  for (auto v : om.vertices()) {
    const auto p = om.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throwInput(path, ": vertex ", v.idx(), " is not finite (", p[0], ", ", p[1], ", ", p[2], ")");
  }
  TriMesh out;
  dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (auto v : om.vertices()) {
    const auto p = om.point(v);
    lo = glm::min(lo, dvec3(p[0], p[1], p[2]));
    hi = glm::max(hi, dvec3(p[0], p[1], p[2]));
  }
  if (om.n_vertices() > 0) out.origin = 0.5 * (lo + hi);
  for (auto v : om.vertices()) {
    const auto p = om.point(v);
    out.positions.push_back(vec3(dvec3(p[0], p[1], p[2]) - out.origin));
    if (opt.check(OpenMesh::IO::Options::VertexNormal)) {
      const auto n = om.normal(v);
      out.normals.emplace_back(n[0], n[1], n[2]);
    }
    if (opt.check(OpenMesh::IO::Options::VertexTexCoord)) {
      const auto t = om.texcoord2D(v);
      out.uvs.emplace_back(t[0], t[1]);
    }
    if (opt.check(OpenMesh::IO::Options::VertexColor)) {
      const auto c = om.color(v);
      out.colors.emplace_back(c[0], c[1], c[2], 255);
    }
  }
  for (auto f : om.faces()) {
    std::vector<std::uint32_t> ring;
    for (auto v : om.fv_range(f)) ring.push_back(std::uint32_t(v.idx()));
    for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
      out.indices.push_back(ring[0]);
      out.indices.push_back(ring[k]);
      out.indices.push_back(ring[k + 1]);
    }
  }
  return out;
}

}  // namespace

std::optional<MeshFormat> meshFormatFromPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".stl") return MeshFormat::kStl;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".glb") return MeshFormat::kGlb;
  return std::nullopt;
}

std::string_view meshExtensions() { return ".obj, .ply, .stl, .off, .glb"; }

std::uint64_t glbBytes(std::uint64_t vertices, std::uint64_t triangles, bool normals, bool uvs, bool colors) {
  std::uint64_t perVertex = 12 + (normals ? 12 : 0) + (uvs ? 8 : 0) + (colors ? 4 : 0);
  return addSat(addSat(28 + kGlbJsonAllowance, mulSat(vertices, perVertex)), mulSat(triangles, 12));
}

void checkGlbSize(std::uint64_t vertices, std::uint64_t triangles, bool normals, bool uvs, bool colors) {
  const std::uint64_t bytes = glbBytes(vertices, triangles, normals, uvs, colors);
  if (bytes > std::numeric_limits<std::uint32_t>::max())
    throwInput("the GLB would be ", formatBytes(bytes), " (", vertices, " vertices, ", triangles,
               " triangles); a glTF binary holds at most 4 GiB — decimate, tile with --window, "
               "or write .ply/.obj");
}

std::uint64_t meshWriteBytes(MeshFormat format, std::uint64_t vertices, std::uint64_t triangles, bool normals,
                             bool uvs, bool colors) {
  constexpr std::uint64_t kStream = std::uint64_t{1} << 20;
  switch (format) {
    case MeshFormat::kGlb:
      return addSat(
          addSat(mulSat(glbBytes(vertices, triangles, normals, uvs, colors), 2), mulSat(triangles, 12)),
          uvs ? mulSat(vertices, 8) : 0);
    default: {
      // The chunks in flight, each of up to kMeshWriteChunk items of at most
      // 256 bytes (an OBJ vertex with UV and normal in the shortest form).
      const std::uint64_t items = std::max(vertices, triangles);
      const std::uint64_t chunks = std::min<std::uint64_t>(
          detail::meshWriteChunksInFlight(), (items + detail::kMeshWriteChunk - 1) / detail::kMeshWriteChunk);
      return addSat(kStream, mulSat(mulSat(chunks, detail::kMeshWriteChunk), 256));
    }
  }
}

void writeMesh(const std::string& path, const TriMesh& mesh, const Metadata& metadata, ProgressSink* progress,
               OutputSet* outputs, const MeshWriteOptions& options, MeshWriteResult* result) {
  const auto format = meshFormatFromPath(path);
  if (!format)
    throw Error(ErrorKind::kUsage, cat(path, ": unknown mesh format (use ", meshExtensions(), ")"));
  if (options.precision < -1 || options.precision > 17)
    throw Error(ErrorKind::kUsage, cat(path, ": precision ", options.precision, " is not in 0 … 17"));
  mesh::validateMesh(mesh);
  if (*format == MeshFormat::kGlb)
    checkGlbSize(mesh.vertexCount(), mesh.triangleCount(), !mesh.normals.empty(), !mesh.uvs.empty(),
                 !mesh.colors.empty());
  const bool normals = !mesh.normals.empty(), uvs = !mesh.uvs.empty(), colors = !mesh.colors.empty();
  checkMemory(addSat(mesh::meshBytes(mesh.vertexCount(), mesh.triangleCount(), normals, uvs, colors,
                                     !mesh.materialIds.empty()),
                     meshWriteBytes(*format, mesh.vertexCount(), mesh.triangleCount(), normals, uvs, colors)),
              cat("writing ", path));
  OutputSet local;
  OutputSet& set = outputSetOr(outputs, local);
  MeshWriteResult done;
  const Timer timer;
  if (*format == MeshFormat::kGlb) {
    writeGlb(path, mesh, metadata, set);
    done.bytes = set.size(path);
  } else {
    detail::writeOwnFormat(path, *format, mesh, options, progress, set, done);
  }
  done.seconds = timer.seconds();
  if (!outputs) local.commit();
  if (result) *result = done;
}

TriMesh readMesh(const std::string& path, Metadata* metadata, ProgressSink* progress) {
  const auto format = meshFormatFromPath(path);
  if (!format)
    throw Error(ErrorKind::kUsage, cat(path, ": unknown mesh format (use ", meshExtensions(), ")"));
  TriMesh m =
      *format == MeshFormat::kGlb ? readGlb(path, metadata) : readWithOpenMesh(path, *format, progress);
  // What validateMesh checks as invariants is, for a file, bad input.
  if (m.indices.size() % 3 != 0) throwInput(path, ": ", m.indices.size(), " indices, not whole triangles");
  for (std::size_t i = 0; i < m.indices.size(); ++i)
    if (m.indices[i] >= m.positions.size())
      throwInput(path, ": triangle ", i / 3, " uses vertex ", m.indices[i], ", but the mesh has ",
                 m.positions.size());
  auto sameCount = [&](std::size_t n, const char* what) {
    if (n != 0 && n != m.positions.size())
      throwInput(path, ": ", n, " ", what, " for ", m.positions.size(), " vertices");
  };
  sameCount(m.normals.size(), "normals");
  sameCount(m.uvs.size(), "texture coordinates");
  sameCount(m.colors.size(), "colours");
  if (m.indices.empty()) throwInput(path, ": no triangles");
  // Positions are floats relative to the origin: a file's doubles may not fit.
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const vec3 p = m.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throwInput(path, ": vertex ", i, " is not finite in single precision (", p.x, ", ", p.y, ", ", p.z,
                 ")");
  }
  for (std::size_t i = 0; i < m.normals.size(); ++i) {
    const vec3 n = m.normals[i];
    if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
      throwInput(path, ": the normal of vertex ", i, " is not finite");
  }
  mesh::validateMesh(m);
  return m;
}

}  // namespace proc::io

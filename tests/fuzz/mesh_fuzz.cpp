// libFuzzer target for every mesh and height-map reader: the first byte
// picks the format (its value modulo kFormats, see kFormatNames), the rest
// is the file. Meshes go through readMesh (OBJ, PLY, STL, OFF, GLB), height
// maps through readHeightMap (PNG 8/16-bit, RAW16 with or without its
// sidecar, EXR, TIFF). For RAW the next two bytes are a little-endian
// length n: n = 0, no sidecar; otherwise the first min(n, rest) bytes are the
// sidecar (<file>.json) and the remainder the samples. Anything may throw proc::Error; what reads
// is valid (indices within the vertices, a grid of the size it claims). The
// readers take paths, so each input goes through files in a per-process
// folder. The memory limit is 512 MiB: a hungry file must be refused by the
// library, below libFuzzer's -rss_limit_mb.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/io/height_map.hpp"
#include "proc/io/mesh_io.hpp"

namespace {

constexpr std::array<const char*, 9> kFormatNames = {"obj", "ply", "stl", "off", "glb",
                                                     "png", "r16", "exr", "tif"};
constexpr std::size_t kFirstImage = 5;

struct Folder {
  std::filesystem::path path;
  Folder() {
    path = std::filesystem::temp_directory_path() / ("proc-fuzz-mesh-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
  }
  ~Folder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

void writeFile(const std::string& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out.flush()) std::abort();  // the harness's own failure, not a finding
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Folder folder;
  static const bool limited = [] {
    proc::setMemoryLimit(std::uint64_t{512} << 20);
    return true;
  }();
  (void)limited;
  if (size == 0) return 0;
  const std::size_t format = data[0] % kFormatNames.size();
  std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::string path = (folder.path / (std::string("in.") + kFormatNames[format])).string();
  const std::string sidecar = path + ".json";
  std::filesystem::remove(sidecar);
  if (kFormatNames[format] == std::string_view("r16")) {
    if (rest.size() < 2) return 0;
    const std::size_t n = std::size_t(std::uint8_t(rest[0])) | std::size_t(std::uint8_t(rest[1])) << 8;
    rest.remove_prefix(2);
    const std::size_t split = std::min(n, rest.size());
    if (split > 0) writeFile(sidecar, rest.substr(0, split));
    rest.remove_prefix(split);
  }
  writeFile(path, rest);
  try {
    if (format < kFirstImage) {
      const proc::mesh::TriMesh m = proc::io::readMesh(path);
      if (m.indices.size() % 3 != 0) std::abort();
      for (std::uint32_t i : m.indices)
        if (i >= m.vertexCount()) std::abort();
    } else {
      const proc::io::HeightMap h = proc::io::readHeightMap(path);
      if (h.heights.width() < 0 || h.heights.height() < 0 ||
          h.heights.size() != h.heights.width() * h.heights.height())
        std::abort();
    }
  } catch (const proc::Error&) {
  }
  return 0;
}

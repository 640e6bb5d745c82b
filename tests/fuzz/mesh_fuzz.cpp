// libFuzzer target for the GLB reader: any bytes read as a mesh or throw
// proc::Error; what reads is a valid mesh (indices within the vertices).
// readMesh takes a path, so each input goes through a per-process file.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "proc/core/error.hpp"
#include "proc/io/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("proc-fuzz-mesh-" + std::to_string(::getpid()) + ".glb"))
          .string();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    const proc::mesh::TriMesh m = proc::io::readMesh(path);
    if (m.indices.size() % 3 != 0) std::abort();
    for (std::uint32_t i : m.indices)
      if (i >= m.vertexCount()) std::abort();
  } catch (const proc::Error&) {
  }
  return 0;
}

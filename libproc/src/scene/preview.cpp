// The scene `proc preview` renders for a single file: a mesh, a height map
// or a grammar, with an automatic camera and a sun.
#include "proc/scene/scene.hpp"

#include <filesystem>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/input_file.hpp"
#include "proc/io/height_map.hpp"
#include "proc/io/image.hpp"
#include "proc/io/mesh_io.hpp"

namespace proc::scene {

SceneDesc sceneForFile(const std::string& path) {
  SceneDesc s;
  s.path = path;
  ObjectDesc o;
  o.name = "preview";
  o.where = path;
  o.file = o.path = path;
  o.fileWhere = path;
  const std::string ext = std::filesystem::path(path).extension().string();
  const bool known = ext == ".lsys" || io::meshFormatFromPath(path) || io::imageFormatFromPath(path);
  // A FIFO or a device is refused before anything opens it for reading.
  if (known) checkInputFile(path);
  if (ext == ".lsys") {
    o.type = ObjectType::kLsystem;
    o.as = "mesh";
  } else if (io::meshFormatFromPath(path)) {
    o.type = ObjectType::kMesh;
  } else if (io::imageFormatFromPath(path)) {
    o.type = ObjectType::kHeightmap;
    o.as = "grid";
    if (const auto cell = io::readHeightMap(path).cellSize) o.cell = *cell;
  } else {
    throwInput(path, ": cannot preview this file: expected a mesh (", io::meshExtensions(),
               "), a height map (", io::imageExtensions(), ") or a grammar (.lsys)");
  }
  s.objects.push_back(o);
  s.rendered.push_back(o.name);
  s.settings.width = 960;
  s.settings.height = 720;
  s.settings.background = vec3(0.30f, 0.36f, 0.45f);
  s.settings.globalAmbient = vec3(0.25f);
  s.settings.spp = 4;
  return s;
}

}  // namespace proc::scene

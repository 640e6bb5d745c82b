// Pictures of a plant for `proc lsystem --preview` and `--trace-images`,
// framed as `proc preview g.lsys` frames them, from the mesh the run already
// has (no second derivation).
#pragma once

#include <string>

#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"
#include "proc/io/image.hpp"
#include "proc/io/output_set.hpp"
#include "proc/mesh/tri_mesh.hpp"

namespace proc::cli {

struct PictureOptions {
  int width = 960;
  int height = 720;
  int spp = 4;
};

/// Renders `mesh` (automatic camera, the default sun, the preview's sky)
/// and writes it to `out` (.png sRGB 8-bit, .exr linear, .tif 16-bit) with
/// `metadata`: into `outputs` if given, else committed at once. The
/// renderer's stats ("bvh", "render", rays) go to `stats`.
void renderPlantPicture(mesh::TriMesh mesh, const std::string& grammar, const PictureOptions& options,
                        const std::string& out, io::Metadata metadata, io::OutputSet* outputs, Stats* stats,
                        ProgressSink* progress = nullptr);

}  // namespace proc::cli

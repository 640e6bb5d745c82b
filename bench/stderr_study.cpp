// The renderer's reported standard error against the error it makes: each
// gallery scene rendered at 4, 16 and 64 spp (and 1 spp, whose estimate comes
// from neighbouring pixels) at a reduced size, its reported figure
// (aa_standard_error, or aa_error_estimate at 1 spp) beside the measured
// luminance RMSE against a 256-spp render of the same scene (less the
// reference's own reported error, in quadrature).
//   build/release/bench/stderr_study [WIDTH HEIGHT] (default 320 180), from the source root
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "proc/core/stats.hpp"
#include "proc/render/renderer.hpp"
#include "proc/scene/scene.hpp"

namespace {

using namespace proc;

double lumRmse(const render::Frame& a, const render::Frame& b) {
  double s = 0;
  const std::size_t n = a.color.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    auto lum = [&](const render::Frame& f) {
      return 0.2126 * f.color[3 * i] + 0.7152 * f.color[3 * i + 1] + 0.0722 * f.color[3 * i + 2];
    };
    const double d = lum(a) - lum(b);
    s += d * d;
  }
  return std::sqrt(s / double(n));
}

}  // namespace

int main(int argc, char** argv) {
  const int W = argc > 2 ? std::atoi(argv[1]) : 320, H = argc > 2 ? std::atoi(argv[2]) : 180;
  std::printf("| scene | spp | render (s) | reported | measured RMSE vs 256 spp | reported / measured |\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  for (const char* name : {"lighting", "plants", "realism", "terrain", "honda"}) {
    const std::string path = std::string("gallery/") + name + ".toml";
    scene::SceneDesc desc = scene::loadScene(path);
    desc.settings.width = W, desc.settings.height = H;
    render::Scene rs;
    scene::buildScene(desc, rs);
    rs.commit(desc.quality);
    const render::Camera cam = scene::resolveCamera(desc, rs.bounds());
    const auto lights = scene::resolveLights(desc);
    render::Settings st = scene::resolveSettings(desc);
    st.width = W, st.height = H;
    st.spp = 256;
    Stats refStats;
    const render::Frame ref = rs.render(cam, lights, st, &refStats);
    const double refError = refStats.metric("aa_standard_error");
    for (int spp : {1, 4, 16, 64}) {
      st.spp = spp;
      Stats stats;
      const render::Frame f = rs.render(cam, lights, st, &stats);
      const double reported = spp > 1 ? stats.metric("aa_standard_error") : stats.metric("aa_error_estimate");
      // The reference's own error taken out in quadrature (independent samples).
      const double raw = lumRmse(f, ref),
                   measured = std::sqrt(std::max(raw * raw - refError * refError, 0.0));
      std::printf("| %s | %d | %.3f | %.5f | %.5f | %.2f |\n", name, spp, stats.time("render"), reported,
                  measured, reported / measured);
    }
  }
  return 0;
}

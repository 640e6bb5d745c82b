#include "texture_cache.hpp"

#include "proc/core/color.hpp"

#include <algorithm>

#include <glm/geometric.hpp>
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/io/image.hpp"
#include "proc/noise/texture.hpp"

namespace proc::scene::detail {

std::shared_ptr<const render::Texture> TextureCache::get(const TextureDesc& d, std::uint64_t seed,
                                                         bool height, bool alpha) {
  if (d.empty()) return nullptr;
  const std::string key = cat(d.spec, "|", seed, "|", height, "|", alpha);
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  std::shared_ptr<const render::Texture> t;
  try {
    t = make(d, seed, height, alpha);
  } catch (const Error& e) {
    throw Error(e.kind(), cat(d.where, ": ", e.what()));
  }
  cache_[key] = t;
  return t;
}

std::shared_ptr<const render::Texture> TextureCache::make(const TextureDesc& d, std::uint64_t seed,
                                                          bool height, bool alpha) {
  if (d.spec == "checker") return render::checkerTexture(512, 8, 0.15f, 0.85f);
  if (auto preset = noise::parsePreset(d.spec)) {
    auto tex = std::make_shared<noise::Texture>(*preset, noise::presetFractal(*preset, seed));
    const noise::Ramp ramp = noise::presetRamp(*preset);
    // Evaluated in texture space: (u, v, 0), band-limited by the lookup's
    // footprint (the longer of its two uv steps; 0 when unknown: unfiltered).
    // A bump map keeps its detail: its differences are taken at fixed steps.
    return std::make_shared<render::ProceduralTexture>([tex, ramp, height](const render::TexCoord& c) {
      const double footprint = height ? 0.0 : double(std::max(glm::length(c.dx), glm::length(c.dy)));
      const double t = tex->filteredPattern(c.uv.x, c.uv.y, 0.0, footprint);
      return height ? vec3(float(t)) : ramp.at(t);
    });
  }
  io::Image img = io::readImage(d.path);
  const int c = alpha && !height && img.channels == 4 ? 4 : img.channels >= 3 ? 3 : 1;
  std::vector<float> texels(std::size_t(img.width) * std::size_t(img.height) * std::size_t(c));
  const bool srgb = img.colorSpace == "sRGB" && !height;
  for (std::size_t i = 0; i < std::size_t(img.width * img.height); ++i)
    for (int k = 0; k < c; ++k) {
      const float v = img.pixels[i * std::size_t(img.channels) + std::size_t(k)];
      texels[i * std::size_t(c) + std::size_t(k)] = srgb && k < 3 ? srgbToLinear(v) : v;  // alpha is linear
    }
  return std::make_shared<render::ImageTexture>(img.width, img.height, c, std::move(texels));
}

}  // namespace proc::scene::detail

#include "texture_cache.hpp"

#include "proc/core/color.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include <glm/geometric.hpp>
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/fractal/escape_time.hpp"
#include "proc/io/image.hpp"
#include "proc/noise/texture.hpp"

namespace proc::scene::detail {

namespace {

// An escape-time image as a texture: the Mandelbrot set (centre −0.5,
// radius 1.25) or a Julia set (centre 0, radius 1.6; "julia" is c =
// −0.8 + 0.156i, "julia:RE,IM" any c) over uv [0, 1]², 1024² texels
// (mip-mapped like any image), the smooth count through the "fire" ramp on
// a log scale, the interior black. A height texture gets the scaled count.
std::shared_ptr<const render::Texture> escapeTexture(const std::string& spec, bool height) {
  fractal::EscapeParams p;
  p.maxIterations = 400;
  fractal::View v;
  v.width = v.height = 1024;
  if (spec == "mandelbrot") {
    v.cx = -0.5, v.cy = 0, v.radius = 1.25;
  } else {
    p.formula = fractal::Formula::kJulia;
    p.julia = {-0.8, 0.156};
    if (spec.size() > 6) {
      const std::size_t comma = spec.find(',');
      p.julia = {std::stod(spec.substr(6, comma - 6)), std::stod(spec.substr(comma + 1))};
    }
    v.cx = 0, v.cy = 0, v.radius = 1.6;
  }
  const fractal::EscapeImage img = fractal::renderEscape(v, p);
  const noise::Ramp ramp = *noise::Ramp::named("fire");
  const int c = height ? 1 : 3;
  std::vector<float> texels(std::size_t(v.width * v.height) * std::size_t(c));
  const double top = std::log1p(double(p.maxIterations));
  for (std::int64_t y = 0; y < v.height; ++y)
    for (std::int64_t x = 0; x < v.width; ++x) {
      const float nu = img.smooth(x, y);
      const double t = nu < 0 ? -1.0 : std::clamp(std::log1p(double(nu)) / top, 0.0, 1.0);
      float* out = texels.data() + std::size_t(y * v.width + x) * std::size_t(c);
      if (height) {
        out[0] = float(t < 0 ? 1.0 : t);
      } else {
        const vec3 col = t < 0 ? vec3(0.0f) : ramp.at(t);
        out[0] = col.x, out[1] = col.y, out[2] = col.z;
      }
    }
  return std::make_shared<render::ImageTexture>(v.width, v.height, c, std::move(texels));
}

}  // namespace

std::shared_ptr<const render::Texture> TextureCache::get(const TextureDesc& d, std::uint64_t seed,
                                                         bool height, bool alpha) {
  if (d.empty()) return nullptr;
  // Images by the file they resolve to (the same name in two included
  // folders is two files); only noise presets depend on the seed.
  const bool noisePreset = d.path.empty() && noise::parsePreset(d.spec).has_value();
  const std::string key = cat(d.path.empty() ? d.spec : d.path, "|", noisePreset ? seed : 0, "|", height, "|",
                              alpha && !d.path.empty());
  auto it = cache_.find(key);
  if (it != cache_.end()) return it->second;
  std::shared_ptr<const render::Texture> t;
  try {
    t = make(d, seed, height, alpha);
  } catch (const Error& e) {
    // At the texture's key, as a location (the object that uses it keeps
    // it, adding its own name after): "file:line:col".
    if (e.location() && e.location()->line > 0) throw;
    FileLoc at;
    const std::size_t c2 = d.where.rfind(':');
    const std::size_t c1 =
        c2 == std::string::npos || c2 == 0 ? std::string::npos : d.where.rfind(':', c2 - 1);
    if (c1 != std::string::npos) {
      at.file = d.where.substr(0, c1);
      at.line = std::atoi(d.where.c_str() + c1 + 1);
      at.column = std::atoi(d.where.c_str() + c2 + 1);
    }
    if (at.line > 0) throw Error(e.kind(), at, e.what());
    throw Error(e.kind(), cat(d.where, ": ", e.what()));
  }
  cache_[key] = t;
  return t;
}

std::shared_ptr<const render::Texture> TextureCache::make(const TextureDesc& d, std::uint64_t seed,
                                                          bool height, bool alpha) {
  if (d.spec == "checker") return render::checkerTexture(512, 8, 0.15f, 0.85f);
  if (d.path.empty() && (d.spec == "mandelbrot" || d.spec == "julia" || d.spec.rfind("julia:", 0) == 0))
    return escapeTexture(d.spec, height);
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
  // Grey + alpha becomes RGBA for a layer (its alpha kept).
  const int c = alpha && !height && (img.channels == 4 || img.channels == 2) ? 4 : img.channels >= 3 ? 3 : 1;
  std::vector<float> texels(std::size_t(img.width) * std::size_t(img.height) * std::size_t(c));
  const bool srgb = img.colorSpace == "sRGB" && !height;
  for (std::size_t i = 0; i < std::size_t(img.width * img.height); ++i)
    for (int k = 0; k < c; ++k) {
      const int from = img.channels == 2 && c == 4 ? (k < 3 ? 0 : 1) : k;
      const float v = img.pixels[i * std::size_t(img.channels) + std::size_t(from)];
      texels[i * std::size_t(c) + std::size_t(k)] = srgb && k < 3 ? srgbToLinear(v) : v;  // alpha is linear
    }
  return std::make_shared<render::ImageTexture>(img.width, img.height, c, std::move(texels));
}

}  // namespace proc::scene::detail

// Textures for the renderer: the Texture interface, image textures with
// mip-maps and their filters, and procedural (solid) textures through a
// callback — `scene` binds the noise module's marble, wood, clouds here, so
// render never includes a generator.
//
// A lookup gets the texture coordinate and its screen-space derivatives
// (from ray differentials): the footprint of the pixel in texture space,
// from which trilinear filtering picks its mip level and anisotropic
// filtering its probes.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>
#include <vector>

#include "proc/core/types.hpp"

namespace proc::render {

enum class Filter {
  kNearest,      ///< nearest texel of level 0
  kBilinear,     ///< bilinear on level 0
  kBicubic,      ///< Catmull-Rom bicubic on level 0 (magnification)
  kTrilinear,    ///< bilinear on the two mip levels around the footprint's size
  kAnisotropic,  ///< several trilinear probes along the footprint's major axis
};
std::optional<Filter> parseFilter(std::string_view name);
std::string_view filterName(Filter f);

enum class Wrap { kRepeat, kClamp };

struct TexCoord {
  dvec2 uv{0.0};  ///< double: a coordinate of 1e9 still wraps exactly
  vec2 dx{0.0f};  ///< d(uv)/d(pixel x) — zero when unknown
  vec2 dy{0.0f};  ///< d(uv)/d(pixel y)
  dvec3 p{0.0};   ///< object-space position (solid textures)
};

class Texture {
 public:
  virtual ~Texture() = default;
  /// Linear RGB.
  virtual vec3 eval(const TexCoord& t, Filter filter) const = 0;
  /// Linear RGB and straight (not premultiplied) alpha; 1 where the
  /// texture has none.
  virtual vec4 evalRgba(const TexCoord& t, Filter filter) const { return vec4(eval(t, filter), 1.0f); }
  /// Whether evalRgba's alpha is the texture's own (an RGBA image).
  virtual bool hasAlpha() const { return false; }
  /// Texels per unit of uv along u (for bump-map differences); 0 = continuous.
  virtual double resolution() const { return 0.0; }
};

/// An image texture: width × height texels of 1, 3 or 4 (RGBA, straight
/// alpha) channels (linear float,
/// row 0 at the top, v = 1 at the top as in OpenGL). The mip pyramid (2×2 box
/// filter, odd sizes rounded up) is built on the first lookup that needs it.
class ImageTexture : public Texture {
 public:
  ImageTexture(std::int64_t width, std::int64_t height, int channels, std::vector<float> texels,
               Wrap wrap = Wrap::kRepeat);
  vec3 eval(const TexCoord& t, Filter filter) const override;
  vec4 evalRgba(const TexCoord& t, Filter filter) const override;
  bool hasAlpha() const override { return channels_ == 4; }
  double resolution() const override { return double(std::max(width_, height_)); }

  std::int64_t width() const { return width_; }
  std::int64_t height() const { return height_; }
  /// Mip levels (1 until a lookup built them).
  int levels() const;
  /// The level a trilinear lookup with these derivatives uses (fractional),
  /// for tests and stats: log2 of the footprint's longer side in texels.
  static float lodOf(vec2 dx, vec2 dy, std::int64_t width, std::int64_t height);
  /// Probes of an anisotropic lookup (1 … 16).
  static int probesOf(vec2 dx, vec2 dy, std::int64_t width, std::int64_t height);

 private:
  struct Level {
    std::int64_t w, h;
    std::vector<float> data;
  };
  void buildMips() const;
  vec4 texel(const Level& l, std::int64_t x, std::int64_t y) const;
  vec4 bilinear(const Level& l, dvec2 uv) const;
  vec4 bicubic(const Level& l, dvec2 uv) const;
  vec4 trilinear(dvec2 uv, float lod) const;

  std::int64_t width_, height_;
  int channels_;
  Wrap wrap_;
  mutable std::vector<Level> levels_;
  mutable std::once_flag mipsOnce_;
};

/// A solid or uv texture from a function: eval(t) = fn(t). Filters do not
/// apply (supersample the pixel instead).
class ProceduralTexture : public Texture {
 public:
  explicit ProceduralTexture(std::function<vec3(const TexCoord&)> fn) : fn_(std::move(fn)) {}
  vec3 eval(const TexCoord& t, Filter) const override { return fn_(t); }

 private:
  std::function<vec3(const TexCoord&)> fn_;
};

/// A checkerboard of `n` × `n` squares per unit of uv (for tests and
/// filtering studies): value a or b.
std::shared_ptr<ImageTexture> checkerTexture(int texels, int squares, float a = 0.0f, float b = 1.0f);

}  // namespace proc::render

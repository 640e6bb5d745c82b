#include "proc/render/texture.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "proc/core/enum_names.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/memory.hpp"

namespace proc::render {

namespace {
constexpr auto kFilterNames = enumNames<Filter>({{Filter::kNearest, "nearest"},
                                                 {Filter::kBilinear, "bilinear"},
                                                 {Filter::kBicubic, "bicubic"},
                                                 {Filter::kTrilinear, "trilinear"},
                                                 {Filter::kAnisotropic, "anisotropic"}});
}  // namespace

std::optional<Filter> parseFilter(std::string_view name) { return kFilterNames.parse(name); }

std::string_view filterName(Filter value) { return kFilterNames.name(value); }

ImageTexture::ImageTexture(std::int64_t width, std::int64_t height, int channels, std::vector<float> texels,
                           Wrap wrap)
    : width_(width), height_(height), channels_(channels), wrap_(wrap) {
  if (width < 1 || height < 1) throwInput("texture size ", width, "x", height, " must be at least 1x1");
  if (channels != 1 && channels != 3 && channels != 4)
    throwInput("textures have 1, 3 or 4 channels, not ", channels);
  if (texels.size() != std::size_t(width) * std::size_t(height) * std::size_t(channels))
    throwInternal("texture: ", texels.size(), " values for ", width, "x", height, "x", channels);
  for (float& v : texels)
    if (!std::isfinite(v)) v = 0.0f;
  // Every level's slot up front: the mips are pushed (once, by whichever
  // tile first minifies) while other tiles read level 0, which must not move.
  int count = 1;
  for (std::int64_t m = std::max(width, height); m > 1; m = (m + 1) / 2) ++count;
  levels_.reserve(std::size_t(count));
  levels_.push_back({width, height, std::move(texels)});
}

int ImageTexture::levels() const { return int(levels_.size()); }

void ImageTexture::buildMips() const {
  std::call_once(mipsOnce_, [this] {
    const int c = channels_;
    checkMemory(std::uint64_t(width_) * std::uint64_t(height_) * std::uint64_t(c) * sizeof(float) / 3 + 1024,
                "texture mip-maps");
    while (levels_.back().w > 1 || levels_.back().h > 1) {
      const Level& a = levels_.back();
      Level b{std::max<std::int64_t>(1, (a.w + 1) / 2), std::max<std::int64_t>(1, (a.h + 1) / 2), {}};
      b.data.resize(std::size_t(b.w * b.h * c));
      for (std::int64_t y = 0; y < b.h; ++y)
        for (std::int64_t x = 0; x < b.w; ++x) {
          const std::int64_t x0 = std::min(2 * x, a.w - 1), x1 = std::min(2 * x + 1, a.w - 1);
          const std::int64_t y0 = std::min(2 * y, a.h - 1), y1 = std::min(2 * y + 1, a.h - 1);
          for (int k = 0; k < c; ++k)
            b.data[std::size_t((y * b.w + x) * c + k)] =
                0.25f *
                (a.data[std::size_t((y0 * a.w + x0) * c + k)] + a.data[std::size_t((y0 * a.w + x1) * c + k)] +
                 a.data[std::size_t((y1 * a.w + x0) * c + k)] + a.data[std::size_t((y1 * a.w + x1) * c + k)]);
        }
      levels_.push_back(std::move(b));
    }
  });
}

vec4 ImageTexture::texel(const Level& l, std::int64_t x, std::int64_t y) const {
  if (wrap_ == Wrap::kRepeat) {
    x %= l.w, y %= l.h;
    if (x < 0) x += l.w;
    if (y < 0) y += l.h;
  } else {
    x = std::clamp<std::int64_t>(x, 0, l.w - 1), y = std::clamp<std::int64_t>(y, 0, l.h - 1);
  }
  const float* t = l.data.data() + std::size_t((y * l.w + x) * channels_);
  return channels_ == 1   ? vec4(t[0], t[0], t[0], 1.0f)
         : channels_ == 3 ? vec4(t[0], t[1], t[2], 1.0f)
                          : vec4(t[0], t[1], t[2], t[3]);
}

namespace {
// Texel-space position of uv on a level: texel centres at integers.
dvec2 texelPos(dvec2 uv, std::int64_t w, std::int64_t h) {
  return {uv.x * double(w) - 0.5, (1.0 - uv.y) * double(h) - 0.5};
}
// Texel coordinates that large are all the same to a float texture; keep
// them finite and exact in int64 (repeat wraps them, clamp clamps them).
double tame(double v) { return std::clamp(v, -4.0e15, 4.0e15); }
}  // namespace

vec4 ImageTexture::bilinear(const Level& l, dvec2 uv) const {
  const dvec2 p = texelPos(uv, l.w, l.h);
  const double fx = std::floor(tame(p.x)), fy = std::floor(tame(p.y));
  const auto x = std::int64_t(fx), y = std::int64_t(fy);
  const float tx = float(tame(p.x) - fx), ty = float(tame(p.y) - fy);
  const vec4 a = glm::mix(texel(l, x, y), texel(l, x + 1, y), tx);
  const vec4 b = glm::mix(texel(l, x, y + 1), texel(l, x + 1, y + 1), tx);
  return glm::mix(a, b, ty);
}

vec4 ImageTexture::bicubic(const Level& l, dvec2 uv) const {
  const dvec2 p = texelPos(uv, l.w, l.h);
  const double fx = std::floor(tame(p.x)), fy = std::floor(tame(p.y));
  const auto x = std::int64_t(fx), y = std::int64_t(fy);
  const float tx = float(tame(p.x) - fx), ty = float(tame(p.y) - fy);
  // Catmull-Rom weights.
  auto weights = [](float t, float w[4]) {
    const float t2 = t * t, t3 = t2 * t;
    w[0] = 0.5f * (-t3 + 2 * t2 - t);
    w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5f * (t3 - t2);
  };
  float wx[4], wy[4];
  weights(tx, wx);
  weights(ty, wy);
  vec4 c(0.0f);
  for (int j = 0; j < 4; ++j) {
    vec4 row(0.0f);
    for (int i = 0; i < 4; ++i) row += wx[i] * texel(l, x - 1 + i, y - 1 + j);
    c += wy[j] * row;
  }
  return c;
}

vec4 ImageTexture::trilinear(dvec2 uv, float lod) const {
  if (!(lod > 0.0f)) return bilinear(levels_[0], uv);  // before reading the size: the mips may be growing
  const int top = int(levels_.size()) - 1;
  if (lod >= float(top)) return bilinear(levels_[std::size_t(top)], uv);
  const int l0 = int(lod);
  const float f = lod - float(l0);
  return glm::mix(bilinear(levels_[std::size_t(l0)], uv), bilinear(levels_[std::size_t(l0 + 1)], uv), f);
}

float ImageTexture::lodOf(vec2 dx, vec2 dy, std::int64_t w, std::int64_t h) {
  const float lx = glm::length(vec2(dx.x * float(w), dx.y * float(h)));
  const float ly = glm::length(vec2(dy.x * float(w), dy.y * float(h)));
  const float m = std::max(lx, ly);
  return m > 0 && std::isfinite(m) ? std::log2(m) : 0.0f;
}

int ImageTexture::probesOf(vec2 dx, vec2 dy, std::int64_t w, std::int64_t h) {
  const float lx = glm::length(vec2(dx.x * float(w), dx.y * float(h)));
  const float ly = glm::length(vec2(dy.x * float(w), dy.y * float(h)));
  const float major = std::max(lx, ly), minor = std::min(lx, ly);
  if (!(major > 1.0f) || !std::isfinite(major)) return 1;
  const float ratio = minor > 0 ? major / std::max(minor, 1e-30f) : 16.0f;
  return std::clamp(int(std::ceil(ratio)), 1, 16);
}

vec3 ImageTexture::eval(const TexCoord& t, Filter filter) const { return vec3(evalRgba(t, filter)); }

vec4 ImageTexture::evalRgba(const TexCoord& t, Filter filter) const {
  const Level& base = levels_[0];
  switch (filter) {
    case Filter::kNearest: {
      const dvec2 p = texelPos(t.uv, base.w, base.h);
      return texel(base, std::int64_t(std::floor(tame(p.x + 0.5))),
                   std::int64_t(std::floor(tame(p.y + 0.5))));
    }
    case Filter::kBilinear: return bilinear(base, t.uv);
    case Filter::kBicubic: return bicubic(base, t.uv);
    case Filter::kTrilinear: {
      const float lod = lodOf(t.dx, t.dy, width_, height_);
      if (lod > 0) buildMips();
      return trilinear(t.uv, lod);
    }
    case Filter::kAnisotropic: {
      const int n = probesOf(t.dx, t.dy, width_, height_);
      if (n <= 1) {
        const float lod = lodOf(t.dx, t.dy, width_, height_);
        if (lod > 0) buildMips();
        return trilinear(t.uv, lod);
      }
      // Probes spread along the major axis, each filtered for the minor one.
      const float lx = glm::length(vec2(t.dx.x * float(width_), t.dx.y * float(height_)));
      const float ly = glm::length(vec2(t.dy.x * float(width_), t.dy.y * float(height_)));
      const vec2 major = lx >= ly ? t.dx : t.dy;
      const float lod = std::log2(std::max(lx, ly) / float(n));
      if (lod > 0) buildMips();
      vec4 c(0.0f);
      for (int k = 0; k < n; ++k) {
        const double s = (double(k) + 0.5) / double(n) - 0.5;
        c += trilinear(t.uv + s * dvec2(major), lod);
      }
      return c / float(n);
    }
  }
  return vec4(0.0f);
}

std::shared_ptr<ImageTexture> checkerTexture(int texels, int squares, float a, float b) {
  std::vector<float> v(std::size_t(texels) * std::size_t(texels));
  for (int y = 0; y < texels; ++y)
    for (int x = 0; x < texels; ++x)
      v[std::size_t(y) * std::size_t(texels) + std::size_t(x)] =
          (((x * squares / texels) + (y * squares / texels)) % 2) ? b : a;
  return std::make_shared<ImageTexture>(texels, texels, 1, std::move(v));
}

}  // namespace proc::render

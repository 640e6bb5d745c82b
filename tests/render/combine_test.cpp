// Texture combine modes (glTexEnv) and blending factors (glBlendFunc), each
// against OpenGL's equation written out here, on one pixel of a flat-lit
// square: Cf is the material's ambient under a global ambient of 1, the
// texture a constant RGBA, the destination the background (or a square
// behind).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "fixtures.hpp"
#include "proc/core/error.hpp"
#include "proc/render/renderer.hpp"
#include "proc/render/texture.hpp"

namespace proc::render {
namespace {

const vec3 kCf(0.6f, 0.3f, 0.2f);       // the lit fragment
const float kAf = 0.7f;                 // its alpha
const vec4 kT(0.2f, 0.9f, 0.5f, 0.4f);  // the texture (RGBA)
const vec3 kCc(0.1f, 0.5f, 0.8f);       // GL_TEXTURE_ENV_COLOR
const vec3 kBg(0.25f, 0.5f, 0.125f);    // what is behind

std::shared_ptr<const Texture> constant(vec4 c, int channels) {
  std::vector<float> t = {c.r, c.g, c.b, c.a};
  if (channels == 3) t.pop_back();
  return std::make_shared<ImageTexture>(1, 1, channels, t);
}

Material lit() {
  Material m;
  m.ambient = kCf;
  m.diffuse = vec3(0.0f);
  m.alpha = kAf;
  return m;
}

// The centre pixel of the square seen from above.
vec3 centre(const Material& m, const Material* below = nullptr) {
  Scene s;
  s.addMesh(test::quad(1.0), dmat4(1.0), {m});
  if (below) s.addMesh(test::quad(1.0), makeTransform(dvec3(0, -1, 0), dvec3(0), dvec3(1)), {*below});
  s.commit();
  Settings st = test::flat(9, 9);
  st.background = kBg;
  const Frame f = s.render(test::orthoCamera({0, 1, 0}, 1.0, {0, 0, -1}), {}, st);
  return test::pixel(f, 4, 4);
}

void expectColor(const vec3& got, const vec3& want, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-5f) << what << " channel " << c;
}

TEST(Combine, EachModeIsOpenGLsEquation) {
  struct Case {
    Combine mode;
    int channels;
    vec3 color;  // OpenGL 1.1 table 3.22/3.23
  };
  const vec3 ct(kT), one(1.0f);
  const Case cases[] = {
      {Combine::kReplace, 4, ct},
      {Combine::kModulate, 4, kCf * ct},
      {Combine::kDecal, 4, kCf * (1.0f - kT.a) + ct * kT.a},
      {Combine::kBlend, 4, kCf * (one - ct) + kCc * ct},
      {Combine::kAdd, 4, kCf + ct},
      {Combine::kDecal, 3, ct},  // RGB: At = 1
  };
  for (const Case& c : cases) {
    Material m = lit();
    m.layers.push_back({constant(kT, c.channels), c.mode, kCc, vec2(1.0f)});
    expectColor(centre(m), c.color, std::string(combineName(c.mode)).c_str());
  }
}

TEST(Combine, LayersCascadeLikeTextureUnits) {
  // Unit 0 modulates, unit 1 decals over its output: C = (Cf·Ct0)(1 − At1) + Ct1·At1.
  Material m = lit();
  const vec4 t1(0.9f, 0.1f, 0.3f, 0.25f);
  m.layers.push_back({constant(kT, 4), Combine::kModulate, vec3(0.0f), vec2(1.0f)});
  m.layers.push_back({constant(t1, 4), Combine::kDecal, vec3(0.0f), vec2(1.0f)});
  expectColor(centre(m), kCf * vec3(kT) * (1.0f - t1.a) + vec3(t1) * t1.a, "cascade");
}

vec3 factor(BlendFactor f, const vec3& cs, float as, const vec3& cd) {
  // glBlendFunc, OpenGL 1.1 tables 4.1 and 4.2; the destination alpha is 1.
  switch (f) {
    case BlendFactor::kZero: return vec3(0.0f);
    case BlendFactor::kOne: return vec3(1.0f);
    case BlendFactor::kSrcColor: return cs;
    case BlendFactor::kOneMinusSrcColor: return vec3(1.0f) - cs;
    case BlendFactor::kDstColor: return cd;
    case BlendFactor::kOneMinusDstColor: return vec3(1.0f) - cd;
    case BlendFactor::kSrcAlpha: return vec3(as);
    case BlendFactor::kOneMinusSrcAlpha: return vec3(1.0f - as);
    case BlendFactor::kDstAlpha: return vec3(1.0f);
    case BlendFactor::kOneMinusDstAlpha: return vec3(0.0f);
  }
  return vec3(-1.0f);
}

TEST(Combine, EachBlendFactorIsOpenGLsEquation) {
  const BlendFactor all[] = {BlendFactor::kZero,     BlendFactor::kOne,
                             BlendFactor::kSrcColor, BlendFactor::kOneMinusSrcColor,
                             BlendFactor::kDstColor, BlendFactor::kOneMinusDstColor,
                             BlendFactor::kSrcAlpha, BlendFactor::kOneMinusSrcAlpha,
                             BlendFactor::kDstAlpha, BlendFactor::kOneMinusDstAlpha};
  for (BlendFactor src : all)
    for (BlendFactor dst : {BlendFactor::kOneMinusSrcAlpha, BlendFactor::kOne, BlendFactor::kSrcColor}) {
      Material m = lit();
      m.blend = true;
      m.blendSrc = src, m.blendDst = dst;
      const vec3 want = kCf * factor(src, kCf, kAf, kBg) + kBg * factor(dst, kCf, kAf, kBg);
      expectColor(centre(m), want,
                  (std::string(blendFactorName(src)) + " " + blendFactorName(dst).data()).c_str());
    }
}

TEST(Combine, TextureAlphaBlendsOverWhatIsBehind) {
  // Modulate makes As = Af·At; the square below is the destination.
  Material m = lit();
  m.layers.push_back({constant(kT, 4), Combine::kModulate, vec3(0.0f), vec2(1.0f)});
  m.blend = true;
  Material red;
  red.ambient = vec3(0.9f, 0.05f, 0.05f);
  red.diffuse = vec3(0.0f);
  const vec3 cs = kCf * vec3(kT);
  const float as = kAf * kT.a;
  expectColor(centre(m, &red), cs * as + red.ambient * (1.0f - as), "over the red square");
}

TEST(Combine, BadLayersAndBlendsAreRefused) {
  Material m;
  m.layers.push_back({nullptr, Combine::kModulate, vec3(0.0f), vec2(1.0f)});
  EXPECT_THROW(validate(m), Error);
  Material a;
  a.alpha = 1.5f;
  EXPECT_THROW(validate(a), Error);
  Material b;
  b.blend = true;
  b.transmissive = vec3(0.5f);
  EXPECT_THROW(validate(b), Error);
}

}  // namespace
}  // namespace proc::render

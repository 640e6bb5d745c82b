#include "proc/noise/texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "proc/core/enum_names.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"

namespace proc::noise {

namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr double kPi = 3.141592653589793;

vec3 hex(unsigned rgb) {
  return vec3(srgbToLinear(float((rgb >> 16) & 255) / 255.0f), srgbToLinear(float((rgb >> 8) & 255) / 255.0f),
              srgbToLinear(float(rgb & 255) / 255.0f));
}

Ramp fromStops(std::initializer_list<std::pair<double, unsigned>> stops) {
  std::string text;
  for (const auto& [pos, rgb] : stops) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%s%g:#%06x", text.empty() ? "" : ",", pos, rgb);
    text += buffer;
  }
  return Ramp::parse(text);
}
}  // namespace

std::string_view Ramp::names() { return "grey, marble, wood, clouds, granite, terrain, fire"; }

std::optional<Ramp> Ramp::named(std::string_view name) {
  if (name == "grey" || name == "gray") return fromStops({{0, 0x000000}, {1, 0xffffff}});
  if (name == "marble") return fromStops({{0, 0x2b2b30}, {0.35, 0x8e8a86}, {0.6, 0xe8e4dc}, {1, 0xfbfaf7}});
  if (name == "wood") return fromStops({{0, 0x5a3518}, {0.45, 0x8a5a2b}, {0.8, 0xc08a4e}, {1, 0xd9a566}});
  if (name == "clouds") return fromStops({{0, 0x3a6ea5}, {0.45, 0x87aee0}, {0.7, 0xe9eef5}, {1, 0xffffff}});
  if (name == "granite")
    return fromStops({{0, 0x1c1a1a}, {0.3, 0x6d6260}, {0.6, 0xb3a29b}, {0.85, 0xd8c6bd}, {1, 0xf4ece6}});
  if (name == "terrain")
    return fromStops({{0, 0x1b3c73},
                      {0.3, 0x3f7cbf},
                      {0.33, 0xd8cf94},
                      {0.45, 0x4f8a3a},
                      {0.7, 0x6e5a3c},
                      {0.85, 0x9a9389},
                      {1, 0xffffff}});
  if (name == "fire")
    return fromStops({{0, 0x000000}, {0.35, 0x8b0000}, {0.6, 0xff6a00}, {0.85, 0xffd700}, {1, 0xffffe0}});
  return std::nullopt;
}

Ramp Ramp::fromText(std::string_view text) {
  if (std::optional<Ramp> ramp = named(text)) return *ramp;
  if (text.find(':') != std::string_view::npos) return parse(text);
  throw Error(ErrorKind::kUsage, cat("--ramp: unknown ramp '", text, "' (named: ", names(),
                                     "; or stops like 0:#000000,1:#ffffff)"));
}

Ramp Ramp::parse(std::string_view text) {
  Ramp ramp;
  std::size_t start = 0;
  int index = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string stop(
        text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    ++index;
    auto bad = [&](const char* why) {
      throw Error(ErrorKind::kUsage, cat("--ramp: stop ", index, " '", stop, "': ", why,
                                         " (expected POSITION:#RRGGBB, e.g. 0:#000000,1:#ffffff)"));
    };
    const std::size_t colon = stop.find(':');
    if (colon == std::string::npos) bad("no ':'");
    char* end = nullptr;
    const std::string posText = stop.substr(0, colon);
    const double pos = std::strtod(posText.c_str(), &end);
    if (posText.empty() || *end != '\0' || !(pos >= 0 && pos <= 1))
      bad("position must be a number in [0, 1]");
    if (!ramp.stops_.empty() && pos < ramp.stops_.back().position) bad("positions must not decrease");
    std::string colour = stop.substr(colon + 1);
    if (!colour.empty() && colour[0] == '#') colour.erase(0, 1);
    if (colour.size() != 6 || colour.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
      bad("colour must be #RRGGBB");
    ramp.stops_.push_back({pos, hex(unsigned(std::strtoul(colour.c_str(), nullptr, 16)))});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (ramp.stops_.size() < 2) throw Error(ErrorKind::kUsage, "--ramp needs at least two stops");
  return ramp;
}

vec3 Ramp::at(double t) const {
  t = std::clamp(t, 0.0, 1.0);
  if (t <= stops_.front().position) return stops_.front().linear;
  for (std::size_t i = 1; i < stops_.size(); ++i) {
    const Stop& a = stops_[i - 1];
    const Stop& b = stops_[i];
    if (t <= b.position) {
      const double span = b.position - a.position;
      const float u = span > 0 ? float((t - a.position) / span) : 1.0f;
      return a.linear + (b.linear - a.linear) * u;
    }
  }
  return stops_.back().linear;
}

namespace {
constexpr auto kPresetNames = enumNames<Preset>({{Preset::kMarble, "marble"},
                                                 {Preset::kWood, "wood"},
                                                 {Preset::kClouds, "clouds"},
                                                 {Preset::kGranite, "granite"}});
}  // namespace

std::optional<Preset> parsePreset(std::string_view name) { return kPresetNames.parse(name); }

std::string_view presetName(Preset value) { return kPresetNames.name(value); }

std::string_view presetNames() {
  static const std::string names = kPresetNames.list();
  return names;
}

FractalParams presetFractal(Preset preset, std::uint64_t seed) {
  FractalParams f;
  f.seed = seed;
  f.dimensions = 3;
  switch (preset) {
    case Preset::kMarble: f.type = FractalType::kTurbulence, f.octaves = 6, f.frequency = 4; break;
    case Preset::kWood: f.type = FractalType::kFbm, f.octaves = 4, f.frequency = 3; break;
    case Preset::kClouds: f.type = FractalType::kFbm, f.octaves = 8, f.frequency = 3; break;
    case Preset::kGranite:
      f.type = FractalType::kTurbulence, f.octaves = 6, f.frequency = 24, f.gain = 0.6;
      break;
  }
  return f;
}

std::vector<float> colourValues(const Grid<float>& values, double lo, double hi, const Ramp* ramp) {
  const std::size_t channels = ramp ? 3 : 1;
  std::vector<float> out(std::size_t(values.size()) * channels);
  for (std::int64_t i = 0; i < values.size(); ++i) {
    const float v = values.data()[i];
    const float t = std::clamp(hi > lo ? float((double(v) - lo) / (hi - lo)) : 0.5f, 0.0f, 1.0f);
    if (ramp) {
      const vec3 c = ramp->at(t);
      for (std::size_t k = 0; k < 3; ++k) out[std::size_t(i) * 3 + k] = c[int(k)];
    } else {
      out[std::size_t(i)] = t;
    }
  }
  return out;
}

Ramp presetRamp(Preset preset) { return *Ramp::named(presetName(preset)); }

Texture::Texture(Preset preset, const FractalParams& fractal) : preset_(preset), fractal_(fractal) {}

Sample Texture::pattern(double x, double y, double z) const {
  const Sample n = fractal_.sample(x, y, z);
  const double bound = std::max(std::fabs(fractal_.boundMin()), std::fabs(fractal_.boundMax()));
  Sample t;
  switch (preset_) {
    case Preset::kMarble: {
      // Perlin's marble: sin(x + turbulence); 5 stripes per unit, k = 4.
      const double k = 4.0 / bound, stripes = 5.0;
      const double phase = kTwoPi * (x * stripes + k * n.value);
      t.value = 0.5 + 0.5 * std::sin(phase);
      const double d = 0.5 * std::cos(phase) * kTwoPi;
      t.gradient[0] = d * (stripes + k * n.gradient[0]);
      for (int i = 1; i < 3; ++i) t.gradient[i] = d * k * n.gradient[i];
      break;
    }
    case Preset::kWood: {
      // Rings around the axis through (0.5, 0.5) along z, perturbed by fBm.
      const double rings = 12.0, k = 0.6 / bound;
      const double dx = x - 0.5, dy = y - 0.5, r = std::sqrt(dx * dx + dy * dy);
      const double phase = kTwoPi * (rings * r + k * n.value);
      t.value = 0.5 + 0.5 * std::sin(phase);
      const double d = 0.5 * std::cos(phase) * kTwoPi;
      const double drx = r > 0 ? dx / r : 0, dry = r > 0 ? dy / r : 0;
      t.gradient[0] = d * (rings * drx + k * n.gradient[0]);
      t.gradient[1] = d * (rings * dry + k * n.gradient[1]);
      t.gradient[2] = d * k * n.gradient[2];
      break;
    }
    case Preset::kClouds: {
      const double contrast = 2.2;
      const double raw = 0.5 + 0.5 * contrast * n.value / bound;
      t.value = std::clamp(raw, 0.0, 1.0);
      if (raw > 0 && raw < 1)
        for (int i = 0; i < 3; ++i) t.gradient[i] = 0.5 * contrast * n.gradient[i] / bound;
      break;
    }
    case Preset::kGranite: {
      const double scale = 2.5 / bound;  // turbulence rarely nears its bound
      const double raw = n.value * scale;
      t.value = std::clamp(raw, 0.0, 1.0);
      if (raw < 1)
        for (int i = 0; i < 3; ++i) t.gradient[i] = n.gradient[i] * scale;
      break;
    }
  }
  return t;
}

namespace {
// The box average of a unit sinusoid of frequency f over a footprint w:
// sinc(π f w), kept to its first lobe (the carrier is gone past f·w = 1).
double sinusoidWeight(double f, double w) {
  const double x = f * w;
  if (!(x > 0)) return 1.0;
  if (x >= 1) return 0.0;
  return std::sin(kPi * x) / (kPi * x);
}
}  // namespace

double Texture::filteredPattern(double x, double y, double z, double footprint) const {
  if (!(footprint > 0) || !std::isfinite(footprint)) return pattern(x, y, z).value;
  const double n = fractal_.filteredValue(x, y, z, 0, footprint);
  const double bound = std::max(std::fabs(fractal_.boundMin()), std::fabs(fractal_.boundMax()));
  switch (preset_) {
    case Preset::kMarble: {
      const double k = 4.0 / bound, stripes = 5.0;
      // The stripes' carrier (5 per unit) fades to its mean like an octave.
      const double w = sinusoidWeight(stripes, footprint);
      return 0.5 + 0.5 * w * std::sin(kTwoPi * (x * stripes + k * n));
    }
    case Preset::kWood: {
      const double rings = 12.0, k = 0.6 / bound;
      const double dx = x - 0.5, dy = y - 0.5, r = std::sqrt(dx * dx + dy * dy);
      const double w = sinusoidWeight(rings, footprint);
      return 0.5 + 0.5 * w * std::sin(kTwoPi * (rings * r + k * n));
    }
    case Preset::kClouds: return std::clamp(0.5 + 0.5 * 2.2 * n / bound, 0.0, 1.0);
    case Preset::kGranite: return std::clamp(n * 2.5 / bound, 0.0, 1.0);
  }
  return 0.5;
}

}  // namespace proc::noise

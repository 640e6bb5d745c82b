// Maps derived from a height field: tangent-space normal maps, bump maps,
// slope and curvature maps. Derivatives are central differences in world
// units: the grid's cell spacing horizontally, heightScale vertically
// (world height = stored height · heightScale). At a clamped border the
// difference becomes one-sided with the right divisor, so a plane is exact
// everywhere; with wrap the grid is treated as periodic (a tileable map).
//
// Tangent space: +x = +column (image right); +y = image up for the OpenGL
// convention (green up, "Y+") or image down for DirectX ("Y−"); +z out of
// the surface. n = normalize(−∂h/∂x, −∂h/∂y, 1).
#pragma once

#include <string_view>
#include <utility>
#include <vector>

#include "proc/core/grid.hpp"

namespace proc::maps {

enum class NormalConvention { kOpenGL, kDirectX };
enum class Border { kClamp, kWrap };

std::string_view conventionName(NormalConvention c);  ///< "opengl" / "directx"

struct DerivativeOptions {
  double heightScale = 1.0;
  Border border = Border::kClamp;
};

struct NormalMapOptions : DerivativeOptions {
  NormalConvention convention = NormalConvention::kOpenGL;
};

/// Unit tangent-space normals, one per sample (parallel over rows).
Grid<vec3> normalMap(const Grid<float>& height, const NormalMapOptions& options = {});

/// Unit tangent-space normals from an analytic gradient of a height field:
/// gradient(x, y) = (∂h/∂x, ∂h/∂y) with y along +row, in world units, heights
/// multiplied by heightScale. n = normalize(−s·hx, ±s·hy, 1) (OpenGL +, DirectX −).
Grid<vec3> normalMapFromGradient(const Grid<vec2>& gradient, double heightScale, NormalConvention convention);

/// Encodes normals as RGB (n + 1) / 2 in [0, 1], interleaved, for a linear
/// 8- or 16-bit image (never sRGB).
std::vector<float> encodeNormals(const Grid<vec3>& normals);

/// Height normalised to [0, 1] over [lo, hi] (clamped), for a 16-bit bump map.
/// lo == hi gives 0.5 everywhere.
Grid<float> normalizeHeight(const Grid<float>& height, float lo, float hi);

/// Smallest and largest height (NaN-free input assumed).
std::pair<float, float> heightRange(const Grid<float>& height);
/// Number of samples below lo or above hi (the ones an integer height map
/// written over [lo, hi] clips). One parallel pass.
std::int64_t countOutside(const Grid<float>& height, float lo, float hi);

/// Slope angle in degrees, 0 (flat) … 90 (vertical).
Grid<float> slopeMap(const Grid<float>& height, const DerivativeOptions& options = {});

/// Mean curvature of the surface z = h(x, y) in 1/world units (positive where
/// the surface is concave up, a valley):
/// H = ((1 + hy²) hxx − 2 hx hy hxy + (1 + hx²) hyy) / (2 (1 + hx² + hy²)^(3/2)).
Grid<float> curvatureMap(const Grid<float>& height, const DerivativeOptions& options = {});

}  // namespace proc::maps

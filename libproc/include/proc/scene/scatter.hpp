// Scattering: placements of instances on a surface seen from above (a
// terrain or a mesh), by rules — a density or a count, a density map, slope
// and height ranges, a minimum distance, a random turn about the up axis and
// a scale range, aligned to up or to the surface normal.
//
// Placement is a pure function of the seed and the world position: raw
// candidates are a Poisson process on the world XZ plane, drawn cell by cell
// of a grid anchored at the world origin (hash of seed and cell); a minimum
// distance thins them as Matérn's hard-core process II (a candidate stays
// when no other candidate within min_distance has a higher priority, the
// priority a hash too); the surface, slope, height and density-map rules are
// applied after the thinning. Every decision therefore looks at most
// min_distance around a candidate, never at the surface's extent: a window
// of the world scatters exactly as the same part of a larger run (with a
// density; a count is met by the highest priorities over the whole surface,
// which a window cannot know).
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>

#include "proc/core/grid.hpp"
#include "proc/core/stats.hpp"
#include "proc/core/types.hpp"
#include "proc/mesh/tri_mesh.hpp"

namespace proc::scene {

/// A surface as a height function of world (x, z): the highest point of it
/// above (x, z), with its normal (facing up).
class ScatterSurface {
 public:
  /// A height field placed by `transform` as render::Scene::addHeightfield
  /// places it. Transforms that keep the up axis vertical (any turn about Y,
  /// scale and translation) are sampled in place; others through a mesh.
  static ScatterSurface fromGrid(const Grid<float>& heights, double heightScale, const glm::dmat4& transform);
  static ScatterSurface fromMesh(const mesh::TriMesh& mesh, const glm::dmat4& transform);

  /// The point and unit normal (y ≥ 0) of the surface at world (x, z); false
  /// off the surface.
  bool sample(dvec2 xz, dvec3& point, dvec3& normal) const;
  /// Nothing to sample (a default-constructed surface).
  bool empty() const { return !grid_ && indices_.empty(); }
  /// The surface's world XZ bounds.
  dvec2 lo() const { return lo_; }
  dvec2 hi() const { return hi_; }

 private:
  bool sampleGrid(dvec2 xz, dvec3& point, dvec3& normal) const;
  bool sampleMesh(dvec2 xz, dvec3& point, dvec3& normal) const;

  dvec2 lo_{0.0}, hi_{0.0};
  // Grid in place: local (x, z) = inverse(xzLinear) · (world xz − xzOffset).
  bool grid_ = false;
  Grid<float> heights_;
  glm::dmat4 transform_{1.0};
  glm::dmat2 toLocal_{1.0};
  double heightScale_ = 1.0;
  // Mesh: world triangles binned on a uniform XZ grid.
  std::vector<dvec3> vertices_;
  std::vector<std::uint32_t> indices_;
  std::vector<std::uint32_t> binStart_, binTris_;
  std::int64_t binsX_ = 0, binsZ_ = 0;
  double binSize_ = 1.0;
};

struct ScatterRules {
  std::uint64_t seed = 0;
  /// Placements per square world unit before the surface rules (slope,
  /// height, map) thin them; 0: from `count`.
  double density = 0.0;
  /// Exactly this many when the rules allow (the highest priorities).
  std::int64_t count = 0;
  double minDistance = 0.0;
  double slopeMax = 90.0;  ///< degrees from up
  dvec2 heightRange{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  dvec2 scaleRange{1.0, 1.0};
  bool alignNormal = false;
  bool randomTurn = true;  ///< a uniform turn about the (aligned) up axis
  int choices = 1;         ///< each placement picks one of this many sources
  /// Keeps a candidate at world (x, z) with this probability (clamped to
  /// 0 … 1); empty: always.
  std::function<double(dvec2)> densityMap;
};

struct Placement {
  glm::dmat4 transform{1.0};
  std::uint32_t choice = 0;
  std::uint64_t priority = 0;  ///< the candidate's hash: a stable per-placement random number
};

/// The upper bound on a density that min_distance allows: 1 / (π d²) is
/// Matérn II's limit; refused past 90% of it (the candidates needed grow as
/// −log(1 − density·π d²)).
double maxScatterDensity(double minDistance);

/// Placements on `surface` in a deterministic order (by priority). Stats:
/// time "scatter", counts "scatter.candidates", "scatter.placed",
/// "scatter.spacing", "scatter.off_surface", "scatter.slope",
/// "scatter.height", "scatter.map" (what each rule removed). `warnings`
/// gets a line when a count cannot be met. Throws Error(kInput) on a density
/// min_distance cannot hold, or kLimit past the memory limit.
std::vector<Placement> scatter(const ScatterSurface& surface, const ScatterRules& rules,
                               Stats* stats = nullptr, std::vector<std::string>* warnings = nullptr);

}  // namespace proc::scene

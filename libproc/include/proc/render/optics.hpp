// Geometric optics of a smooth interface: mirror reflection, refraction by
// Snell's law (n1 sin θi = n2 sin θt) and the Fresnel reflectance of a
// dielectric. Directions are unit vectors; `n` is the unit normal on the
// side the ray comes from (dot(d, n) < 0). Header-only: these sit on every
// secondary ray.
#pragma once
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "proc/core/types.hpp"

namespace proc::render {

/// Mirror reflection of direction d about the unit normal n: d − 2 (d·n) n.
inline vec3 reflect(const vec3& d, const vec3& n) { return d - 2.0f * glm::dot(d, n) * n; }

/// Snell's law: the refracted direction of d entering through the interface
/// with normal n, eta = n_from / n_to (1/1.5 entering glass from air).
/// Returns false at total internal reflection (sin θt > 1); `out` is then
/// unchanged. `out` is normalised.
inline bool refract(const vec3& d, const vec3& n, float eta, vec3& out) {
  const float cosi = -glm::dot(d, n);
  const float k = 1.0f - eta * eta * (1.0f - cosi * cosi);
  if (k < 0.0f) return false;
  out = glm::normalize(eta * d + (eta * cosi - std::sqrt(k)) * n);
  return true;
}

/// Fresnel reflectance of unpolarised light at a smooth dielectric
/// interface: the mean of the s and p reflectances, cosIncident = cos θi in
/// [0, 1], eta = n_from / n_to. 1 at total internal reflection; at normal
/// incidence ((1 − eta) / (1 + eta))²; the p part vanishes at Brewster's
/// angle tan θB = 1/eta. (Also called the Fresnel equations; Schlick's
/// formula approximates this.)
inline double fresnelDielectric(double cosIncident, double eta) {
  const double ci = std::clamp(cosIncident, 0.0, 1.0);
  const double sin2t = eta * eta * (1.0 - ci * ci);
  if (sin2t >= 1.0) return 1.0;
  const double ct = std::sqrt(1.0 - sin2t);
  const double rs = (eta * ci - ct) / (eta * ci + ct);
  const double rp = (ci - eta * ct) / (ci + eta * ct);
  return 0.5 * (rs * rs + rp * rp);
}

}  // namespace proc::render

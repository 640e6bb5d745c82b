#include "proc/render/optics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace proc::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Optics, ReflectionKeepsTheAngleAndTheSpeed) {
  const vec3 n(0, 1, 0);
  const vec3 d = glm::normalize(vec3(1, -2, 0.5f));
  const vec3 r = reflect(d, n);
  EXPECT_NEAR(glm::length(r), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(r, n), -glm::dot(d, n), 1e-6f);  // angle of incidence = angle of reflection
  EXPECT_NEAR(r.x, d.x, 1e-6f);                         // tangential part unchanged
  EXPECT_NEAR(r.z, d.z, 1e-6f);
}

TEST(Optics, RefractionObeysSnellsLaw) {
  const vec3 n(0, 1, 0);
  for (double deg : {0.0, 15.0, 30.0, 60.0, 89.0}) {
    const double a = deg * kPi / 180;
    const vec3 d(float(std::sin(a)), float(-std::cos(a)), 0.0f);
    const float eta = 1.0f / 1.5f;  // air into glass
    vec3 t;
    ASSERT_TRUE(refract(d, n, eta, t)) << deg;
    const double sinT = std::sqrt(1.0 - double(t.y) * double(t.y));
    EXPECT_NEAR(1.0 * std::sin(a), 1.5 * sinT, 1e-5) << deg;  // n1 sin θi = n2 sin θt
    EXPECT_LT(t.y, 0.0f);
    EXPECT_NEAR(glm::length(t), 1.0f, 1e-6f);
  }
}

TEST(Optics, TotalInternalReflectionPastTheCriticalAngle) {
  const vec3 n(0, 1, 0);
  const double critical = std::asin(1.0 / 1.5);  // glass into air: 41.81°
  vec3 t(7.0f);
  const double below = critical - 0.01, above = critical + 0.01;
  EXPECT_TRUE(refract(vec3(float(std::sin(below)), float(-std::cos(below)), 0), n, 1.5f, t));
  t = vec3(7.0f);
  EXPECT_FALSE(refract(vec3(float(std::sin(above)), float(-std::cos(above)), 0), n, 1.5f, t));
  EXPECT_EQ(t, vec3(7.0f));  // untouched on failure
  EXPECT_EQ(fresnelDielectric(std::cos(above), 1.5), 1.0);
}

TEST(Optics, FresnelAtNormalIncidenceBrewsterAndGrazing) {
  // Normal incidence, air → glass: ((1 − 1.5) / (1 + 1.5))² = 0.04.
  EXPECT_NEAR(fresnelDielectric(1.0, 1.0 / 1.5), 0.04, 1e-12);
  EXPECT_NEAR(fresnelDielectric(1.0, 1.5), 0.04, 1e-12);  // symmetric in direction
  EXPECT_NEAR(fresnelDielectric(0.7, 1.0), 0.0, 1e-15);   // no interface
  // Brewster's angle tan θB = n2/n1: p vanishes, R = rs²/2 with
  // rs = (cos θi − n cos θt)/(cos θi + n cos θt) and θi + θt = 90°.
  const double n2 = 1.5, thetaB = std::atan(n2), thetaT = kPi / 2 - thetaB;
  const double rs = (std::cos(thetaB) - n2 * std::cos(thetaT)) / (std::cos(thetaB) + n2 * std::cos(thetaT));
  EXPECT_NEAR(fresnelDielectric(std::cos(thetaB), 1.0 / n2), 0.5 * rs * rs, 1e-12);
  // Grazing incidence reflects everything; unpolarised reflectance never
  // falls as the angle grows (from outside and from inside the glass).
  EXPECT_NEAR(fresnelDielectric(0.0, 1.0 / 1.5), 1.0, 1e-12);
  for (double eta : {1.0 / 1.5, 1.5}) {
    double last = 0;
    for (int tenth = 0; tenth <= 900; ++tenth) {
      const double r = fresnelDielectric(std::cos(tenth * kPi / 1800), eta);
      EXPECT_GE(r, last - 1e-15) << tenth / 10.0 << " deg, eta " << eta;
      EXPECT_LE(r, 1.0);
      last = r;
    }
  }
}

}  // namespace
}  // namespace proc::render

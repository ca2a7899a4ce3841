// Beam-theory references against independently computed values (docs/validation.md, section 1)
// and closed forms of the uniform cantilever.
#include "engine/theory/beam_theory.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace ancf {
namespace {

const Material kSteelNu0{2.1e11, 0.0, 7850, 0};

TEST(BeamTheory, TaperedMomentValuesOfTheReferenceFile) {
  const CantileverInput paper{1.0, Section{0.01, 0.03, 0.01, 0.03}, kSteelNu0};
  // M = 1.09038 N m: v = 8.0769230769e-4 m (linear); M = 1090.38 N m: tip rotation 1 rad. The
  // moments are given to 6 digits, so the values agree to the rounding of M (5e-6 relative).
  constexpr double kSixDigits = 1e-5;
  const CantileverResponse small = LinearCantilever(paper, Vec3::Zero(), Vec3(0, 0, 1.09038), false);
  EXPECT_NEAR(small.tip_displacement.y(), 8.0769230769e-4, kSixDigits * 8.0769230769e-4);
  const CantileverResponse large = ElasticaEndMoment(paper, 1090.38);
  EXPECT_NEAR(large.tip_rotation.z(), 1.0, kSixDigits);
  // The elastica tends to the linear solution for small moments.
  const CantileverResponse tiny = ElasticaEndMoment(paper, 1.09038);
  EXPECT_NEAR(tiny.tip_displacement.y(), small.tip_displacement.y(), 1e-6 * small.tip_displacement.y());  // O(theta^2)
}

TEST(BeamTheory, UniformCantileverClosedForms) {
  const double a = 0.02, b = 0.03, L = 1.0, E = 2.1e11, nu = 0.3, G = E / (2 * (1 + nu));
  const CantileverInput in{L, Section{a, a, b, b}, Material{E, nu, 7850, 0}};
  const double Iz = b * a * a * a / 12, Iy = a * b * b * b / 12, A = a * b;
  const double k = 10 * (1 + nu) / (12 + 11 * nu);
  const CantileverResponse r = LinearCantilever(in, Vec3(100, 10, -20), Vec3(0, 3, 4), true);
  EXPECT_NEAR(r.tip_displacement.x(), 100 * L / (E * A), 1e-12);
  EXPECT_NEAR(r.tip_displacement.y(), 10 * L * L * L / (3 * E * Iz) + 10 * L / (k * G * A) + 4 * L * L / (2 * E * Iz),
              1e-12);
  EXPECT_NEAR(r.tip_displacement.z(), -20 * L * L * L / (3 * E * Iy) - 20 * L / (k * G * A) - 3 * L * L / (2 * E * Iy),
              1e-12);
  EXPECT_NEAR(r.tip_rotation.z(), 10 * L * L / (2 * E * Iz) + 4 * L / (E * Iz), 1e-12);
  EXPECT_NEAR(r.tip_rotation.y(), 20 * L * L / (2 * E * Iy) + 3 * L / (E * Iy), 1e-12);
  // Square section: J = 0.140577 a^4 (Saint-Venant).
  EXPECT_NEAR(SaintVenantTorsionConstant(0.01, 0.01) / 1e-8, 0.140577, 1e-6);
  EXPECT_DOUBLE_EQ(CowperShearFactor(0.0), 10.0 / 12.0);
}

}  // namespace
}  // namespace ancf

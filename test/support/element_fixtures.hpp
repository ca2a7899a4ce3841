// Test helpers: reference coordinates of straight elements, random rotations and states, and
// finite-difference tolerances shared by the element tests.
#pragma once

#include <random>

#include <Eigen/Geometry>

#include "engine/element/beam_element.hpp"

namespace ancf::test {

// Straight element of length l [m] from origin o along the orthonormal frame (ex, ey, ez):
// positions o and o + l ex, unit gradients ex, ey, ez at both nodes.
inline Vec24 StraightReference(double l, const Vec3& o = Vec3::Zero(), const Mat3& frame = Mat3::Identity()) {
  Vec24 e0;
  for (int node = 0; node < 2; ++node) {
    e0.segment<3>(12 * node) = o + node * l * frame.col(0);
    e0.segment<3>(12 * node + 3) = frame.col(0);
    e0.segment<3>(12 * node + 6) = frame.col(1);
    e0.segment<3>(12 * node + 9) = frame.col(2);
  }
  return e0;
}

// A random proper rotation (uniform enough for tests), deterministic for a given engine.
inline Mat3 RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// Apply x -> R x + c to positions and R to gradients.
inline Vec24 RigidMotion(const Vec24& e, const Mat3& R, const Vec3& c) {
  Vec24 out;
  for (int k = 0; k < kShapeFunctions; ++k) {
    const bool position = (k % 4 == 0);
    out.segment<3>(3 * k) = R * e.segment<3>(3 * k) + (position ? c : Vec3::Zero());
  }
  return out;
}

// A moderately deformed state: reference plus uniform random perturbation of size amp.
inline Vec24 Perturbed(const Vec24& e0, double amp, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-amp, amp);
  Vec24 e = e0;
  for (int i = 0; i < kElementDofs; ++i) e(i) += u(rng);
  return e;
}

inline constexpr Taper kAllTapers[] = {Taper::kI, Taper::kII, Taper::kIIConsistent};

// The paper's element: 1 m, 10 mm -> 30 mm square, steel.
inline Section PaperSection() { return Section{0.01, 0.03, 0.01, 0.03}; }

}  // namespace ancf::test

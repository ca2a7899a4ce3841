// Modal analysis: the paper's Table 1 (simply supported tapered beam, taper I and II, 1 and 10
// elements) after one common scale factor, and the rigid modes of a free-free beam.
#include "engine/modal/modal.hpp"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "constraints/all.hpp"

namespace ancf {
namespace {

// Supports of DESIGN §4: at x = 0 position fixed and (r_y)_z = 0; at x = L y and z fixed.
ModalResult SimplySupported(Taper taper, int elements) {
  Model model;
  TaperedBeamSpec beam;
  beam.elements = elements;
  beam.taper = taper;
  model.AddTaperedBeam(beam);
  const int tip = model.num_nodes() - 1;
  model.AddConstraint(std::make_unique<SphericalToGround>(0, Vec3::Zero()));
  model.AddConstraint(std::make_unique<TorsionLock>(0, model.node_reference(0)));
  model.AddConstraint(std::make_unique<Roller>(tip, std::array<bool, 3>{false, true, true}, Vec3(1.0, 0.0, 0.0)));
  const Assembly assembly(model);
  ModalSettings settings;
  settings.modes = 24;
  return ComputeModes(assembly, model.reference(), Eigen::VectorXd::Zero(assembly.num_lambda()), settings);
}

// The paper's columns: 1st, 2nd bending, torsion, 3rd, 4th bending (10 elements), longitudinal;
// bending frequencies of the square section come in pairs and count once.
std::vector<double> TableColumn(const ModalResult& r, bool ten_elements) {
  std::vector<double> bending;
  double torsion = 0.0, axial = 0.0;
  for (const Mode& m : r.modes) {
    if (m.kind == "bending-y" || m.kind == "bending-z") {
      if (bending.empty() || m.frequency_hz > bending.back() * (1.0 + 1e-6)) bending.push_back(m.frequency_hz);
    } else if (m.kind == "torsion" && torsion == 0.0) {
      torsion = m.frequency_hz;
    } else if (m.kind == "axial" && axial == 0.0) {
      axial = m.frequency_hz;
    }
  }
  if (ten_elements) return {bending.at(0), bending.at(1), torsion, bending.at(2), bending.at(3), axial};
  return {bending.at(0), bending.at(1), torsion, axial};
}

TEST(ModalTable1, AllTwentyAncfEntriesMatchAfterOneScaleFactor) {
  // Table 1 of the paper (unit unstated), columns ANCF I 1el, II 1el, I 10el, II 10el.
  const std::vector<double> paper[] = {{0.7425, 32.412, 6.6619, 8.2118},
                                       {0.5556, 32.411, 4.3672, 8.2119},
                                       {0.4796, 2.1654, 2.7872, 4.9098, 8.8814, 8.1149},
                                       {0.4773, 2.1559, 2.7631, 4.8877, 8.8414, 8.1150}};
  const std::vector<double> ours[] = {TableColumn(SimplySupported(Taper::kI, 1), false),
                                      TableColumn(SimplySupported(Taper::kII, 1), false),
                                      TableColumn(SimplySupported(Taper::kI, 10), true),
                                      TableColumn(SimplySupported(Taper::kII, 10), true)};
  // One common scale factor: least squares over the logarithms.
  double log_sum = 0.0;
  int count = 0;
  for (int c = 0; c < 4; ++c) {
    ASSERT_EQ(paper[c].size(), ours[c].size());
    for (std::size_t i = 0; i < paper[c].size(); ++i, ++count) log_sum += std::log(paper[c][i] / ours[c][i]);
  }
  ASSERT_EQ(count, 20);
  const double scale = std::exp(log_sum / count);
  // shared/reference: paper ~ 0.010190 x f[Hz] for this material.
  EXPECT_NEAR(scale, 0.010190, 1e-5);
  // The issue: each entry within 2e-4 relative (the table prints 4-5 digits).
  constexpr double kTable1Tolerance = 2e-4;
  for (int c = 0; c < 4; ++c) {
    for (std::size_t i = 0; i < paper[c].size(); ++i) {
      EXPECT_NEAR(scale * ours[c][i] / paper[c][i], 1.0, kTable1Tolerance) << "column " << c << " row " << i;
    }
  }
}

TEST(ModalFreeFree, SixRigidModesLabelledRigid) {
  Model model;
  TaperedBeamSpec beam;
  beam.elements = 6;
  model.AddTaperedBeam(beam);
  const Assembly assembly(model);
  const ModalResult r = ComputeModes(assembly, model.reference(), Eigen::VectorXd());
  ASSERT_TRUE(r.report.ok()) << r.report.message;
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r.modes[i].kind, "rigid") << i;
  EXPECT_NE(r.modes[6].kind, "rigid");
  EXPECT_GT(r.modes[6].frequency_hz, 1.0);
  // Unit modal mass.
  const Eigen::MatrixXd M(View(assembly.qq_pattern(), assembly.mass_values()));
  EXPECT_NEAR(r.modes[7].shape.dot(M * r.modes[7].shape), 1.0, 1e-12);
}

}  // namespace
}  // namespace ancf

// The spin_up executable: the transverse tip deflection stays bounded although the final spin
// rate exceeds the first bending frequency (geometric stiffening), the mean axial tip
// displacement after the spin-up against the centrifugal stretch of a uniform bar, the hub's
// prescribed angle and the kinetic energy of the rigid spin, IDA against generalized-alpha, and
// the summary's keys.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

namespace fs = std::filesystem;

// The classic data: L [m], E A [N], rho A [kg/m], w_s [rad/s], T_s [s]; the hub's inertia about z.
constexpr double kL = 10.0, kEA = 2.8e7, kRhoA = 1.2, kOmega = 4.0, kSpinTime = 15.0, kHubInertia = 0.1;

TEST(SpinUpExecutable, TipStaysBoundedAndStretchesAsTheCentrifugalBar) {
  const fs::path csv = fs::temp_directory_path() / "ancfdae_spin_up.csv";
  const test::CommandResult r = test::RunExecutable("spin_up", "--json - --csv " + csv.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scenario"], "spin_up");
  EXPECT_EQ(j["status"], "success");
  for (const char* key : {"input", "final", "max_abs_tip_transverse", "stats", "status", "reason", "flag"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const auto c = test::ReadCsv(csv);
  for (const char* column : {"t", "hub_angle", "tip_axial", "tip_transverse", "kinetic", "elastic", "driver_torque"}) {
    ASSERT_EQ(c.count(column), 1u) << column;
  }
  const std::vector<double>& t = c.at("t");
  ASSERT_EQ(t.size(), 601u);  // 30 s every 0.05 s
  // The prescribed angle after the spin-up: w_s (t - T_s / 2), 90 rad at 30 s.
  EXPECT_NEAR(c.at("hub_angle").back(), kOmega * (30.0 - 0.5 * kSpinTime), 1e-9);
  // Bounded: the quasi-static lag under the angular acceleration peaks at 0.40 m (a linear
  // floating-frame model, without the centrifugal stiffening, grows without bound above the
  // first bending frequency 3.8 rad/s); after the spin-up only a residual vibration is left.
  const double max_transverse = j["max_abs_tip_transverse"];
  EXPECT_GT(max_transverse, 0.3);
  EXPECT_LT(max_transverse, 0.45);
  double after = 0.0, axial = 0.0, kinetic = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 20.0) continue;
    after = std::max(after, std::abs(c.at("tip_transverse")[k]));
    axial += c.at("tip_axial")[k];
    kinetic += c.at("kinetic")[k];
    ++n;
  }
  EXPECT_LT(after, 0.01);
  // The stretch of a uniform bar spinning at w: rho A w^2 L^3 / (3 E A) = 2.286e-4 m; the mean
  // over the last 10 s agrees within 1 % (measured -0.2 % at 10 elements: the mesh, and the
  // foreshortening of the residual vibration).
  const double stretch = kRhoA * kOmega * kOmega * kL * kL * kL / (3.0 * kEA);
  EXPECT_NEAR(axial / n, stretch, 1e-2 * stretch);
  // The kinetic energy of the rigid spin: (rho A L^3 / 3 + I_hub) w^2 / 2, within 0.1 % (the
  // stretch and the residual vibration).
  const double rigid = 0.5 * (kRhoA * kL * kL * kL / 3.0 + kHubInertia) * kOmega * kOmega;
  EXPECT_NEAR(kinetic / n, rigid, 1e-3 * rigid);
  fs::remove(csv);
}

TEST(SpinUpExecutable, IdaAndGeneralizedAlphaAgree) {
  // The first 6 s of the spin-up on 4 elements: the tip lags by 0.357 m. IDA at rtol 1e-8 and
  // HHT at dt = 2e-3 agree within 5e-4 relative (measured 1.2e-4; HHT at dt = 5e-4 moves by
  // 6e-6).
  const std::string common = "--elements 4 --t-end 6 --json - ";
  const test::CommandResult ida = test::RunExecutable("spin_up", common + "--integrator ida --rtol 1e-8");
  const test::CommandResult hht = test::RunExecutable("spin_up", common + "--integrator hht");
  ASSERT_EQ(ida.exit_code, 0) << ida.err;
  ASSERT_EQ(hht.exit_code, 0) << hht.err;
  const nlohmann::json a = nlohmann::json::parse(ida.out)["final"], b = nlohmann::json::parse(hht.out)["final"];
  const double transverse = b["tip_transverse"];
  EXPECT_LT(transverse, -0.3);
  EXPECT_NEAR(a["tip_transverse"].get<double>(), transverse, 5e-4 * std::abs(transverse));
  EXPECT_NEAR(a["tip_axial"].get<double>(), b["tip_axial"].get<double>(), 5e-4 * std::abs(transverse));
  EXPECT_NEAR(a["hub_angle"].get<double>(), b["hub_angle"].get<double>(), 1e-12);
}

}  // namespace
}  // namespace ancf

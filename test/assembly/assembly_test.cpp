// Assembly: fixed patterns, the assembled tangent against finite differences of the assembled
// forces (elements, damping, follower moments, gravity), mass and energies, constraint blocks.
#include "engine/assembly/assembly.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "constraints/clamp.hpp"
#include "constraints/force_elements.hpp"
#include "constraints/joints.hpp"
#include "constraints/spherical_to_ground.hpp"
#include "engine/assembly/threads.hpp"
#include "engine/model/dofs.hpp"
#include "engine/model/rigid_body.hpp"

namespace ancf {
namespace {

// Central-difference step on coordinates of order 1 (m or -), and the relative tolerance of the
// difference quotient on entries of the order of the largest one (truncation h^2, round-off eps/h).
constexpr double kFdStep = 1e-6;
constexpr double kFdRelTolerance = 1e-6;
constexpr double kRelRoundoff = 1e-12;

Model TwoBeamModel(double damping) {
  Model model;
  TaperedBeamSpec a;
  a.name = "a";
  a.elements = 3;
  a.material.damping = damping;
  model.AddTaperedBeam(a);
  TaperedBeamSpec b;
  b.name = "b";
  b.elements = 2;
  b.material.damping = damping;
  b.start = Vec3(0.0, 0.5, 0.0);
  b.axis = Vec3(0.0, 0.6, 0.8);
  b.y_axis = Vec3(1.0, 0.0, 0.0);
  b.taper = Taper::kI;
  model.AddTaperedBeam(b);
  model.AddGravity({Vec3(0.0, -9.81, 0.0), TimeFunction::Ramp(0.0, 2.0)});
  model.AddNodalForce({3, Vec3(1.0, 2.0, -3.0), {}});
  model.AddNodalMoment({3, Vec3(50.0, -20.0, 100.0), {}});
  model.AddNodalMoment({6, Vec3(0.0, 30.0, 0.0), {}});
  model.AddConstraint(MakeClamp(0, model.node_reference(0)));
  model.AddConstraint(MakeSphericalToGround(4, Vec3(0.0, 0.5, 0.0)));
  return model;
}

// TwoBeamModel(1e-3) with a rigid body at kBodyPosition (node body) and a point mass on node 2.
const Vec3 kBodyPosition(1.5, 0.2, -0.1);
struct BeamsAndBody {
  Model model;
  int body;
};
BeamsAndBody BeamsBodyAndPointMass() {
  BeamsAndBody m{TwoBeamModel(1e-3), 0};
  RigidBodySpec body;
  body.mass = 2.0;
  body.inertia << 0.3, -0.01, 0.02, -0.01, 0.25, 0.0, 0.02, 0.0, 0.2;
  body.position = kBodyPosition;
  m.body = m.model.AddRigidBody(body);
  m.model.AddPointMass(2, 0.7);
  return m;
}

// A state near the reference: coordinates within 0.02 of it, velocities within 0.4 [m/s or 1/s].
std::pair<Eigen::VectorXd, Eigen::VectorXd> PerturbedState(const Model& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  Eigen::VectorXd q = model.reference(), v(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    q(i) += u(rng);
    v(i) = 20 * u(rng);
  }
  return {q, v};
}

Eigen::MatrixXd Dense(const CscPattern& p, std::span<const double> values) { return Eigen::MatrixXd(View(p, values)); }

TEST(Assembly, TangentMatchesFiniteDifferencesOfForces) {
  const Model model = TwoBeamModel(1e-3);
  const Assembly assembly(model);
  const int n = assembly.num_q();
  const auto [q, v] = PerturbedState(model, 4);
  const Instant at{0.7, 0.8};
  std::vector<double> K(static_cast<std::size_t>(assembly.qq_pattern().nnz()), 0.0), C = K;
  ASSERT_TRUE(assembly.AddTangent(at, q, v, 1.0, 0.0, 0.0, K));
  ASSERT_TRUE(assembly.AddTangent(at, q, v, 0.0, 1.0, 0.0, C));
  const Eigen::MatrixXd Kd = Dense(assembly.qq_pattern(), K), Cd = Dense(assembly.qq_pattern(), C);
  Eigen::MatrixXd Kfd(n, n), Cfd(n, n);
  Eigen::VectorXd Qp(n), Qm(n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd qp = q, qm = q, vp = v, vm = v;
    qp(j) += kFdStep;
    qm(j) -= kFdStep;
    vp(j) += kFdStep;
    vm(j) -= kFdStep;
    assembly.CalcForces(at, qp, v, Qp);
    assembly.CalcForces(at, qm, v, Qm);
    Kfd.col(j) = -(Qp - Qm) / (2 * kFdStep);
    assembly.CalcForces(at, q, vp, Qp);
    assembly.CalcForces(at, q, vm, Qm);
    Cfd.col(j) = -(Qp - Qm) / (2 * kFdStep);
  }
  EXPECT_LT((Kfd - Kd).cwiseAbs().maxCoeff(), kFdRelTolerance * Kd.cwiseAbs().maxCoeff());
  EXPECT_LT((Cfd - Cd).cwiseAbs().maxCoeff(), kFdRelTolerance * Cd.cwiseAbs().maxCoeff());
  // Weights combine linearly and the mass enters with wM.
  std::vector<double> H(K.size(), 0.0);
  assembly.AddTangent(at, q, v, 2.0, 3.0, 5.0, H);
  const Eigen::MatrixXd M = Dense(assembly.qq_pattern(), assembly.mass_values());
  EXPECT_LT((Dense(assembly.qq_pattern(), H) - 2 * Kd - 3 * Cd - 5 * M).cwiseAbs().maxCoeff(),
            kRelRoundoff * Kd.cwiseAbs().maxCoeff());
}

TEST(AssemblyThreads, ColourClassesShareNoNodeAndResultsAreBitwiseIdentical) {
  // Two beams (300 + 41 elements, colour classes above the parallel threshold), damped, bent.
  Model model;
  TaperedBeamSpec a;
  a.name = "a";
  a.elements = 300;
  a.material.damping = 1e-3;
  model.AddTaperedBeam(a);
  TaperedBeamSpec b = a;
  b.name = "b";
  b.elements = 41;
  b.start = Vec3(0.0, 1.0, 0.0);
  model.AddTaperedBeam(b);
  model.AddGravity({Vec3(0.0, -9.81, 0.0), {}});
  Eigen::VectorXd q = model.reference(), v = Eigen::VectorXd::Zero(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    q(i) += 1e-4 * std::sin(0.37 * static_cast<double>(i));
    v(i) = std::cos(0.11 * static_cast<double>(i));
  }
  Eigen::VectorXd Q[2], Mv[2];
  std::vector<double> k[2];
  for (int t = 0; t < 2; ++t) {
    SetElementThreads(t + 1);
    const Assembly assembly(model);
    EXPECT_EQ(assembly.threads(), HaveOpenMp() ? t + 1 : 1);
    // Classes of chunks: every element once, in chunks of at most kChunkElements consecutive
    // elements, and no node in two chunks of one class.
    std::vector<int> seen(model.elements().size(), 0);
    for (const auto& color : assembly.element_colors()) {
      std::vector<int> nodes;  // each chunk's distinct nodes
      for (const Assembly::ElementChunk& chunk : color) {
        EXPECT_GT(chunk.end, chunk.begin);
        EXPECT_LE(chunk.end - chunk.begin, kChunkElements);
        std::vector<int> chunk_nodes;
        for (int el = chunk.begin; el < chunk.end; ++el) {
          ++seen[static_cast<std::size_t>(el)];
          for (int node : model.elements()[static_cast<std::size_t>(el)].nodes) chunk_nodes.push_back(node);
        }
        std::sort(chunk_nodes.begin(), chunk_nodes.end());
        chunk_nodes.erase(std::unique(chunk_nodes.begin(), chunk_nodes.end()), chunk_nodes.end());
        nodes.insert(nodes.end(), chunk_nodes.begin(), chunk_nodes.end());
      }
      std::sort(nodes.begin(), nodes.end());
      EXPECT_EQ(std::adjacent_find(nodes.begin(), nodes.end()), nodes.end());
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size()));
    EXPECT_EQ(assembly.element_colors().size(), 2u);  // chains: two classes
    Q[t].resize(assembly.num_q());
    ASSERT_TRUE(assembly.CalcForces({0.1, 1.0}, q, v, Q[t]));
    k[t].assign(static_cast<std::size_t>(assembly.qq_pattern().nnz()), 0.0);
    ASSERT_TRUE(assembly.AddTangent({0.1, 1.0}, q, v, 1.0, 0.5, 2.0, k[t]));
    // SetTangent's first writers are the same on any number of threads.
    std::vector<double> set(k[t].size(), std::numeric_limits<double>::quiet_NaN());
    ASSERT_TRUE(assembly.SetTangent({0.1, 1.0}, q, v, 1.0, 0.5, 2.0, set));
    EXPECT_TRUE(set == k[t]);
    Mv[t].resize(assembly.num_q());
    assembly.MultiplyMass(v, Mv[t]);
  }
  SetElementThreads(0);
  // Bitwise: exact equality, not a tolerance.
  EXPECT_TRUE((Q[0].array() == Q[1].array()).all());
  EXPECT_TRUE((Mv[0].array() == Mv[1].array()).all());
  EXPECT_TRUE(k[0] == k[1]);
}

TEST(AssemblyThreads, NegativeCountIsRejected) {
  try {
    SetElementThreads(-1);
    FAIL() << "accepted -1 threads";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "threads = -1: must be >= 0 (0 = automatic)");
  }
  EXPECT_EQ(RequestedElementThreads(), 0);
}

TEST(Assembly, InvertedElementIsReportedNotEvaluatedSilently) {
  const Model model = TwoBeamModel(0.0);
  const Assembly assembly(model);
  Eigen::VectorXd q = model.reference(), v = Eigen::VectorXd::Zero(assembly.num_q()), Q(assembly.num_q());
  EXPECT_TRUE(assembly.CalcForces({}, q, v, Q));
  // Node 1's r_y flipped: the elements on both sides turn inside out near it.
  q.segment<3>(NodeDof(1, kSlopeY)) *= -1.0;
  EXPECT_FALSE(assembly.CalcForces({}, q, v, Q));
}

TEST(Assembly, MassEnergiesAndGravityAreConsistent) {
  const Model model = TwoBeamModel(0.0);
  const Assembly assembly(model);
  const int n = assembly.num_q();
  const Eigen::MatrixXd M = Dense(assembly.qq_pattern(), assembly.mass_values());
  // A unit translation along z: v^T M v = total mass.
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  for (int node = 0; node < model.num_nodes(); ++node) v(NodeDof(node, 2)) = 1.0;
  EXPECT_NEAR(2.0 * assembly.KineticEnergy(v), model.mass(), kRelRoundoff * model.mass());
  EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), kRelRoundoff * M.cwiseAbs().maxCoeff());
  // The element-by-element product equals the assembled sparse matrix times x.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(n), Mx(n);
  for (int i = 0; i < n; ++i) x(i) = u(rng);
  assembly.MultiplyMass(x, Mx);
  const Eigen::VectorXd Mx_sparse = View(assembly.qq_pattern(), assembly.mass_values()) * x;
  EXPECT_LT((Mx - Mx_sparse).cwiseAbs().maxCoeff(), kRelRoundoff * Mx_sparse.cwiseAbs().maxCoeff());
  // Gravity potential: V = -Q_g^T q, so lifting everything by 1 m along y changes V by m g.
  const Instant at{2.5, 1.0};
  Eigen::VectorXd q = model.reference(), lifted = q;
  for (int node = 0; node < model.num_nodes(); ++node) lifted(NodeDof(node, 1)) += 1.0;
  EXPECT_NEAR(assembly.GravityPotential(at, lifted) - assembly.GravityPotential(at, q), 9.81 * model.mass(),
              kRelRoundoff * 9.81 * model.mass());
  // Ramp: half the gravity at t = 1 s, none at t = 0.
  EXPECT_NEAR(assembly.GravityPotential({1.0, 1.0}, lifted) - assembly.GravityPotential({1.0, 1.0}, q),
              0.5 * 9.81 * model.mass(), 1e-9);
  EXPECT_EQ(assembly.GravityPotential({0.0, 1.0}, lifted), 0.0);
  EXPECT_NEAR(assembly.StrainEnergy(q), 0.0, 1e-20);
}

// AddTangent's mass weight adds wM M of the whole model, the beams', the rigid body's and the
// point mass's: wM times the assembled mass matrix (mass_values), independent of the stiffness
// and damping weights.
TEST(Assembly, TheMassWeightAddsTheWholeMassMatrix) {
  const Model model = BeamsBodyAndPointMass().model;
  const Assembly assembly(model);
  ASSERT_FALSE(model.nodal_masses().empty());
  const auto [q, v] = PerturbedState(model, 5);
  constexpr double wM = 3.0;
  const std::span<const double> mass = assembly.mass_values();
  std::vector<double> m(mass.size(), 0.0), kcm(mass.size(), 0.0), kc(mass.size(), 0.0);
  ASSERT_TRUE(assembly.AddTangent({}, q, v, 0.0, 0.0, wM, m));
  ASSERT_TRUE(assembly.AddTangent({}, q, v, 1.0, 0.5, wM, kcm));
  ASSERT_TRUE(assembly.AddTangent({}, q, v, 1.0, 0.5, 0.0, kc));
  const double scale = *std::max_element(mass.begin(), mass.end()) * wM;
  for (std::size_t k = 0; k < mass.size(); ++k) {
    EXPECT_NEAR(m[k], wM * mass[k], kRelRoundoff * scale) << "entry " << k;
    EXPECT_NEAR(kcm[k] - kc[k], wM * mass[k], kRelRoundoff * (scale + std::abs(kc[k]))) << "entry " << k;
  }
}

TEST(Assembly, SetTangentAssignsWhatZeroingAndAddingGive) {
  // Beams with follower moments and a follower distributed force, a rigid body, a point mass, a
  // spring from the body to a beam node and a revolute joint between the beams: coordinate
  // blocks no element writes (the spring's, the joint's Hessian blocks, the body's), which
  // SetTangent must zero, and element blocks it assigns at their first writer.
  // Named, not a structured binding: clang 14's lambdas cannot capture those.
  BeamsAndBody setup = BeamsBodyAndPointMass();
  Model& model = setup.model;
  const int b = setup.body;
  const auto side = [&](int node) { return JointSide{node, model.node_reference(node), "node", false}; };
  model.AddForceElement(
      MakeSpringDamper({side(b), side(5), kBodyPosition, model.node_reference(5).head<3>(), 250.0, 3.0, -1.0}));
  JointSpec joint;
  joint.type = JointType::kRevolute;
  joint.node = side(2);
  joint.to = side(6);
  joint.point = model.node_reference(2).head<3>();
  model.AddConstraint(MakeJoint(joint));
  model.AddDistributedForce({0, Vec3(0.0, 0.0, 40.0), true, 0.1, -1.0, {}});  // follower: adds after the mass
  const Assembly assembly(model);
  const auto [q, v] = PerturbedState(model, 6);
  const auto nnz = static_cast<std::size_t>(assembly.qq_pattern().nnz());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [wK, wC, wM] : {std::array{1.0, 0.5, 3.0}, std::array{2.0, 0.0, 0.0}}) {
    std::vector<double> added(nnz, 0.0), set(nnz, nan);  // stale values SetTangent must overwrite
    ASSERT_TRUE(assembly.AddTangent({0.3, 1.0}, q, v, wK, wC, wM, added));
    ASSERT_TRUE(assembly.SetTangent({0.3, 1.0}, q, v, wK, wC, wM, set));
    // Bitwise with wK != 0 (the same sums in the same order; NaN compares unequal).
    EXPECT_TRUE(set == added) << "wK " << wK;
  }
  // wK = 0: the mass first, then the damped elements (another order: round-off).
  std::vector<double> added(nnz, 0.0), set(nnz, nan);
  ASSERT_TRUE(assembly.AddTangent({0.3, 1.0}, q, v, 0.0, 0.5, 3.0, added));
  ASSERT_TRUE(assembly.SetTangent({0.3, 1.0}, q, v, 0.0, 0.5, 3.0, set));
  const double scale =
      Eigen::Map<const Eigen::VectorXd>(added.data(), static_cast<Eigen::Index>(nnz)).cwiseAbs().maxCoeff();
  for (std::size_t k = 0; k < nnz; ++k) EXPECT_NEAR(set[k], added[k], kRelRoundoff * scale) << "entry " << k;
}

TEST(Assembly, ConstraintBlocksAndPatterns) {
  const Model model = TwoBeamModel(0.0);
  const Assembly assembly(model);
  EXPECT_EQ(assembly.num_lambda(), 15);
  EXPECT_EQ(assembly.constraint_offset(1), 12);
  EXPECT_EQ(assembly.g_pattern().rows, 15);
  EXPECT_EQ(assembly.g_pattern().nnz(), 12 * 12 + 3 * 3);  // dense rows x coordinates per constraint
  std::vector<double> g(static_cast<std::size_t>(assembly.g_pattern().nnz()));
  assembly.CalcConstraintJacobian({}, model.reference(), g);
  const Eigen::MatrixXd G = Dense(assembly.g_pattern(), g);
  EXPECT_EQ(G(12, NodeDof(4, 0)), 1.0);
  EXPECT_EQ(G(5, 5), 1.0);
  Eigen::VectorXd phi(15);
  assembly.CalcPhi({}, model.reference(), phi);
  EXPECT_EQ(phi.cwiseAbs().maxCoeff(), 0.0);
  // Every node block and every element block is in the coordinate pattern.
  EXPECT_GE(assembly.qq_pattern().Find(NodeDof(1, 11), NodeDof(0, 0)), 0);
  EXPECT_EQ(assembly.qq_pattern().Find(NodeDof(0, 0), NodeDof(2, 0)), -1);
}

}  // namespace
}  // namespace ancf

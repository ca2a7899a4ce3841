// Dense constrained modal analysis and mode classification (see modal.hpp).
#include "engine/modal/modal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Spectra/SymGEigsShiftSolver.h>

#include "engine/assembly/equation_of_motion.hpp"
#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"
#include "engine/linalg/kkt_system.hpp"
#include "engine/model/dofs.hpp"

namespace ancf {
namespace {

// A share above this makes the mode that kind; otherwise it is mixed [-].
constexpr double kDominantShare = 0.5;

// Masks of the coordinates that carry each kind of motion, in the reference section frame (e1
// tangent, e2 = y, e3 = z: the node's reference gradients, orthonormalized) of each node: axial r.e1, r_x.e1; bending
// about z r.e2, r_x.e2, r_y.e1; bending about y r.e3, r_x.e3, r_z.e1; torsion r_y.e3, r_z.e2. Each part is phi
// restricted to those components, mapped back to global coordinates.
Mat3 ReferenceFrame(const Model& model, int node) {
  const Vec12 r = model.node_reference(node);
  Mat3 frame;
  frame.col(0) = r.segment<3>(kSlopeX).normalized();
  frame.col(1) = (r.segment<3>(kSlopeY) - r.segment<3>(kSlopeY).dot(frame.col(0)) * frame.col(0)).normalized();
  frame.col(2) = frame.col(0).cross(frame.col(1));
  return frame;
}

// The four parts of phi: axial, bending about z (y), bending about y (z), torsion.
void SplitParts(const Model& model, const Eigen::VectorXd& phi, Eigen::VectorXd (&parts)[4]) {
  const int n = model.num_dofs();
  for (auto& p : parts) p = Eigen::VectorXd::Zero(n);
  for (const Body& body : model.bodies()) {
    for (int node : body.nodes) {
      const Mat3 R = ReferenceFrame(model, node);
      // Local components of the four nodal vectors.
      Vec3 c[4];
      for (int k = 0; k < 4; ++k) c[k] = R.transpose() * phi.segment<3>(NodeDof(node, 3 * k));
      // (part, vector k, local axis i)
      const int table[][3] = {{0, 0, 0}, {0, 1, 0}, {2, 0, 1}, {2, 1, 1}, {2, 2, 0},
                              {1, 0, 2}, {1, 1, 2}, {1, 3, 0}, {3, 2, 2}, {3, 3, 1}};
      for (const auto& t : table) {
        parts[t[0]].segment<3>(NodeDof(node, 3 * t[1])) += c[t[1]](t[2]) * R.col(t[2]);
      }
    }
  }
}

EnergySplit Split(const Model& model, const Eigen::Map<const SparseMatrix>& M, const Eigen::VectorXd& phi) {
  Eigen::VectorXd parts[4];
  SplitParts(model, phi, parts);
  const double total = phi.dot(M * phi);
  EnergySplit s;
  s.axial = parts[0].dot(M * parts[0]) / total;
  s.bending_y = parts[1].dot(M * parts[1]) / total;
  s.bending_z = parts[2].dot(M * parts[2]) / total;
  s.torsion = parts[3].dot(M * parts[3]) / total;
  return s;
}

ModeKind Kind(const EnergySplit& s) {
  const std::pair<double, ModeKind> shares[] = {{s.axial, ModeKind::kAxial},
                                                {s.bending_y, ModeKind::kBendingY},
                                                {s.bending_z, ModeKind::kBendingZ},
                                                {s.torsion, ModeKind::kTorsion}};
  for (const auto& [share, kind] : shares) {
    if (share > kDominantShare) return kind;
  }
  return ModeKind::kMixed;
}

// Modes whose omega^2 agree within this relative gap are one eigenspace [-]: the pairs of a
// symmetric section agree to round-off (2e-10 on the clamped-clamped square beam), distinct
// modes of the models here by far more than this.
constexpr double kDegenerateGap = 1e-8;
// The dense solver's eigenvalues carry an absolute error of order eps lambda_max, which splits a
// slender beam's pairs by more than that gap (up to 1.5e-7 relative on the square beams of the
// tests): within kDenseResolution eps lambda_max its modes are one eigenspace too [-]. Measured
// on the modal tests and examples: pairs split by at most 0.8 eps lambda_max, distinct elastic
// modes lie at least 1.5e8 eps lambda_max apart.
constexpr double kDenseResolution = 10.0;
// Whether omega^2 values a and b [rad^2/s^2] are one eigenspace, `floor` the solver's absolute
// resolution.
bool Degenerate(double a, double b, double floor) {
  return std::abs(a - b) <= std::max(kDegenerateGap * std::abs(b), floor);
}

// The solver returns an eigenspace of several modes in a basis that round-off picks, so their
// splits and kinds would change with the order of a sum. Each cluster is rotated, in M, to the
// basis that diagonalizes its bending-y energy, by decreasing share (a square section's pair:
// one pure bending-y mode, one pure bending-z), each vector signed so that its largest entry
// is positive. So that the last requested mode's cluster is whole, the solvers return the rest
// of it (dense: all of it; sparse: one mode more, a pair's partner), dropped after the rotation
// (sparse: the one farthest from the shift, at either end).
void AlignDegenerateModes(const Model& model, const Eigen::Map<const SparseMatrix>& M, const Eigen::VectorXd& w2,
                          double floor, Eigen::MatrixXd& vectors) {
  const int count = static_cast<int>(w2.size());
  for (int first = 0; first < count;) {
    int last = first + 1;
    while (last < count && Degenerate(w2(last), w2(first), floor)) ++last;
    const int c = last - first;
    if (c > 1) {
      Eigen::MatrixXd phi = vectors.middleCols(first, c);
      // M-orthonormal: phi L^-T with L L^T = phi^T M phi.
      const Eigen::MatrixXd gram = phi.transpose() * (M * phi);
      const Eigen::LLT<Eigen::MatrixXd> llt(gram);
      phi = llt.matrixU().solve<Eigen::OnTheRight>(phi);
      Eigen::MatrixXd bending_y(phi.rows(), c);
      for (int j = 0; j < c; ++j) {
        Eigen::VectorXd parts[4];
        SplitParts(model, phi.col(j), parts);
        bending_y.col(j) = parts[1];
      }
      const Eigen::MatrixXd share = bending_y.transpose() * (M * bending_y);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(share);
      // Eigen orders the eigenvalues increasingly.
      phi = phi * eig.eigenvectors().rowwise().reverse();
      for (int j = 0; j < c; ++j) {
        Eigen::Index at = 0;
        phi.col(j).cwiseAbs().maxCoeff(&at);
        if (phi(at, j) < 0.0) phi.col(j) = -phi.col(j);
      }
      vectors.middleCols(first, c) = phi;
    }
    first = last;
  }
}

// Spectra operator y = (K - sigma M)^-1 x restricted to Phi_q y = 0: the KKT solve
// [K - sigma M, G^T; G, 0][y; z] = [x; 0] with KLU, factored once per shift.
class ConstrainedShiftInvert {
 public:
  using Scalar = double;
  ConstrainedShiftInvert(const Assembly& assembly, std::span<const double> k, std::span<const double> g)
      : n_(assembly.num_q()),
        m_(assembly.num_lambda()),
        kkt_(assembly.qq_pattern(), assembly.g_pattern()),
        k_(k),
        g_(g),
        mass_(assembly.mass_values()),
        rhs_(n_ + m_) {}
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void set_shift(double sigma) {
    std::fill(kkt_.values().begin(), kkt_.values().end(), 0.0);
    kkt_.AddToH(1.0, k_);
    kkt_.AddToH(-sigma, mass_);
    kkt_.AddConstraintJacobian(g_);
    if (!kkt_.Factor()) {
      throw std::runtime_error("K - sigma M is singular on the constraint null space at sigma = " +
                               FormatNumber(sigma));
    }
  }
  void perform_op(const double* x, double* y) const {
    rhs_.head(n_) = Eigen::Map<const Eigen::VectorXd>(x, n_);
    rhs_.tail(m_).setZero();
    if (!kkt_.Solve(rhs_)) rhs_.setConstant(std::numeric_limits<double>::quiet_NaN());
    Eigen::Map<Eigen::VectorXd>(y, n_) = rhs_.head(n_);
  }

 private:
  int n_, m_;
  KktSystem kkt_;
  std::span<const double> k_, g_, mass_;
  mutable Eigen::VectorXd rhs_;  // Spectra calls perform_op on a const operator
};

// Spectra's B operator: y = M x.
class MassProduct {
 public:
  using Scalar = double;
  explicit MassProduct(const Assembly& assembly) : M_(View(assembly.qq_pattern(), assembly.mass_values())) {}
  Eigen::Index rows() const { return M_.rows(); }
  Eigen::Index cols() const { return M_.cols(); }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<Eigen::VectorXd>(y, M_.rows()) = M_ * Eigen::Map<const Eigen::VectorXd>(x, M_.cols());
  }

 private:
  Eigen::Map<const SparseMatrix> M_;
};

}  // namespace

void Validate(const ModalSettings& s) {
  RequireCount(s.modes >= 1, "modes", s.modes, ">= 1");
  RequireCount(s.dense_max_dofs >= 1, "dense_max_dofs", s.dense_max_dofs, ">= 1");
  RequireParameter(true, "shift", s.shift, "rad2/s2", "finite");
  RequireParameter(s.tolerance > 0.0 && s.tolerance < 1.0, "tolerance", s.tolerance, "", "in (0, 1)");
  RequireCount(s.max_iterations >= 1, "max_iterations", s.max_iterations, ">= 1");
  RequireParameter(s.rigid_threshold >= 0.0 && s.rigid_threshold < 1.0, "rigid_threshold", s.rigid_threshold, "",
                   "in [0, 1)");
}

ModeFamilies GroupModes(const ModalResult& result, double pair_tolerance) {
  ModeFamilies f;
  for (const Mode& m : result.modes) {
    if (m.kind == ModeKind::kBendingY || m.kind == ModeKind::kBendingZ) {
      if (f.bending.empty() || m.frequency_hz > f.bending.back() * (1.0 + pair_tolerance))
        f.bending.push_back(m.frequency_hz);
    } else if (m.kind == ModeKind::kTorsion) {
      f.torsion.push_back(m.frequency_hz);
    } else if (m.kind == ModeKind::kAxial) {
      f.axial.push_back(m.frequency_hz);
    }
  }
  return f;
}

ModalResult ComputeModes(const Assembly& assembly, const Eigen::VectorXd& q, const Eigen::VectorXd& lambda,
                         const ModalSettings& settings) {
  Validate(settings);
  const int n = assembly.num_q(), m = assembly.num_lambda();
  if (q.size() != n || lambda.size() != m) {
    throw std::invalid_argument("modal analysis: q has " + std::to_string(q.size()) + " entries (expected " +
                                std::to_string(n) + "), lambda " + std::to_string(lambda.size()) + " (expected " +
                                std::to_string(m) + ")");
  }
  const Instant at{0.0, 1.0};
  // Tangent stiffness with load stiffness and constraint Hessian (the equation of motion's
  // tangent with wK = 1 alone), the mass, and G at q.
  EquationOfMotion eom(assembly);
  std::vector<double> k(static_cast<std::size_t>(assembly.qq_pattern().nnz()), 0.0);
  eom.AddTangent(at, q, Eigen::VectorXd::Zero(n), lambda, 1.0, 0.0, 0.0, k);
  // Symmetric part (follower loads make K unsymmetric; the modal problem uses (K + K^T)/2).
  const CscPattern& p = assembly.qq_pattern();
  std::vector<double> k_sym(k.size());
  for (Index c = 0; c < p.cols; ++c) {
    for (Index e = p.colptr[c]; e < p.colptr[c + 1]; ++e) k_sym[e] = 0.5 * (k[e] + k[p.Find(c, p.rowind[e])]);
  }
  k = std::move(k_sym);
  const Eigen::Map<const SparseMatrix> M = View(p, assembly.mass_values());
  eom.EvaluateConstraintJacobian(at, q);
  const std::span<const double> g = eom.constraint_jacobian();
  const bool dense = settings.solver == ModalSettings::Solver::kDense ||
                     (settings.solver == ModalSettings::Solver::kAuto && n <= settings.dense_max_dofs);
  ModalResult result;
  Eigen::VectorXd eigenvalues;  // omega^2, ascending
  Eigen::MatrixXd vectors;      // full coordinates
  double largest = 0.0;         // scale of the reduced spectrum for the rigid test
  long null_dimension = n;
  double resolution = 0.0;  // absolute resolution of the eigenvalues [rad^2/s^2] beyond kDegenerateGap
  if (dense) {
    // K, the null-space basis T, the reduced pencil and its eigenvectors: about six n x n.
    RequireDenseFits("solver", n, 6, "the modal problem",
                     "sparse (--solver sparse; solver: \"sparse\" in a model file)");
    // Null-space basis of Phi_q (linearized constraints), then the reduced dense problem.
    const Eigen::MatrixXd K(View(p, k));
    Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n);
    if (m > 0) T = Eigen::FullPivLU<Eigen::MatrixXd>(Eigen::MatrixXd(View(assembly.g_pattern(), g))).kernel();
    null_dimension = T.cols();
    // Reduced pencil, symmetrically scaled by diag(M_r)^-1/2: position and slope coordinates
    // differ in mass by the squared section size, and the scaling keeps the Cholesky reduction
    // accurate for the lowest modes.
    Eigen::MatrixXd Kr = T.transpose() * K * T;
    Eigen::MatrixXd Mr = T.transpose() * M * T;
    const Eigen::VectorXd scale = Mr.diagonal().cwiseAbs().cwiseSqrt().cwiseInverse();
    Kr = scale.asDiagonal() * Kr * scale.asDiagonal();
    Mr = scale.asDiagonal() * Mr * scale.asDiagonal();
    Kr = 0.5 * (Kr + Kr.transpose());
    Mr = 0.5 * (Mr + Mr.transpose());
    T = T * scale.asDiagonal();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(Kr, Mr);
    if (eig.info() != Eigen::Success) {
      result.report.message =
          "generalized eigenproblem failed (mass matrix not positive definite on the constraint null space)";
      result.report.status = SolveReport::Status::kNoConvergence;
      result.report.flag = "EIGEN_FAIL";
      return result;
    }
    largest = eig.eigenvalues().cwiseAbs().maxCoeff();
    // The requested modes and the rest of the last one's eigenspace (AlignDegenerateModes).
    const int available = static_cast<int>(eig.eigenvalues().size());
    int count = std::min(settings.modes, available);
    resolution = kDenseResolution * std::numeric_limits<double>::epsilon() * largest;
    while (count < available && Degenerate(eig.eigenvalues()(count), eig.eigenvalues()(count - 1), resolution)) {
      ++count;
    }
    eigenvalues = eig.eigenvalues().head(count);
    vectors = T * eig.eigenvectors().leftCols(count);
  } else {
    // Shift-invert Lanczos on the constrained pencil; the start vector is mapped into the null
    // space by one operator application. It is pseudo-random (fixed seed: deterministic):
    // a symmetric start vector would never see the second mode of a pair of equal frequencies
    // (square sections), which single-vector Lanczos needs round-off or asymmetry to find.
    // A singular K - sigma M (Spectra factors in its constructor) is a reported failure.
    try {
      ConstrainedShiftInvert op(assembly, k, g);
      MassProduct bop(assembly);
      // One mode more than requested where there is room: the partner of a last mode that is
      // one of a pair (AlignDegenerateModes).
      const int nev = std::min(settings.modes + 1, n - m - 1);
      const int ncv = std::min(n - m, std::max(3 * nev + 1, 30));
      Spectra::SymGEigsShiftSolver<ConstrainedShiftInvert, MassProduct, Spectra::GEigsMode::ShiftInvert> solver(
          op, bop, nev, ncv, settings.shift);
      std::mt19937 rng(12345);
      std::uniform_real_distribution<double> uniform(-1.0, 1.0);
      Eigen::VectorXd start(n), mapped(n);
      for (int i = 0; i < n; ++i) start(i) = uniform(rng);
      const Eigen::VectorXd m_start = M * start;
      op.perform_op(m_start.data(), mapped.data());
      solver.init(mapped.data());
      solver.compute(Spectra::SortRule::LargestMagn, settings.max_iterations, settings.tolerance,
                     Spectra::SortRule::SmallestAlge);
      if (solver.info() != Spectra::CompInfo::Successful) {
        result.report.message = "shift-invert Lanczos did not converge in " + std::to_string(settings.max_iterations) +
                                " iterations (" + std::to_string(settings.modes) + " modes requested)";
        result.report.status = SolveReport::Status::kNoConvergence;
        result.report.flag = "SPECTRA_NOT_CONVERGING";
        return result;
      }
      eigenvalues = solver.eigenvalues();
      vectors = solver.eigenvectors();
      // The rigid test needs the spectrum's scale: the largest diagonal ratio K_ii / M_ii bounds it.
      for (Index c = 0; c < p.cols; ++c) {
        const Index d = p.Find(c, c);
        largest = std::max(largest, k[d] / assembly.mass_values()[d]);
      }
      null_dimension = n - m;
    } catch (const std::runtime_error& e) {
      result.report.message = std::string("shift-invert Lanczos: ") + e.what();
      result.report.status = SolveReport::Status::kSingular;
      result.report.flag = "SPECTRA_SHIFT_SINGULAR";
      return result;
    }
  }
  AlignDegenerateModes(assembly.model(), M, eigenvalues, resolution, vectors);
  // Drop the extra modes: the highest (dense), or the one farthest from the shift (sparse: the
  // modes + 1 nearest it, ascending, so the lowest when they straddle it).
  while (eigenvalues.size() > settings.modes) {
    const Eigen::Index last = eigenvalues.size() - 1;
    const bool first =
        !dense && std::abs(eigenvalues(0) - settings.shift) > std::abs(eigenvalues(last) - settings.shift);
    if (first) {
      eigenvalues = eigenvalues.tail(last).eval();
      vectors = vectors.rightCols(last).eval();
    } else {
      eigenvalues.conservativeResize(last);
      vectors.conservativeResize(Eigen::NoChange, last);
    }
  }
  for (int i = 0; i < eigenvalues.size(); ++i) {
    Mode mode;
    mode.index = i + 1;
    const double w2 = eigenvalues(i);
    const bool rigid = std::abs(w2) <= settings.rigid_threshold * largest;
    const bool unstable = !rigid && w2 < 0.0;
    // Rigid modes keep their round-off value; an unstable one is reported negative.
    mode.omega_rad_s = unstable ? -std::sqrt(-w2) : std::sqrt(std::max(w2, 0.0));
    mode.growth_rate = unstable ? std::sqrt(-w2) : 0.0;
    mode.frequency_hz = mode.omega_rad_s / (2.0 * std::numbers::pi);
    mode.shape = vectors.col(i);
    mode.shape /= std::sqrt(mode.shape.dot(M * mode.shape));
    mode.energy_split = Split(assembly.model(), M, mode.shape);
    mode.kind = rigid ? ModeKind::kRigid : unstable ? ModeKind::kUnstable : Kind(mode.energy_split);
    result.modes.push_back(std::move(mode));
  }
  result.report.status = SolveReport::Status::kSuccess;
  result.report.flag = "EIGEN_OK";
  result.report.message = std::to_string(eigenvalues.size()) + " modes (" + (dense ? "dense" : "sparse shift-invert") +
                          ", constraint null space of dimension " + std::to_string(null_dimension) + ")";
  return result;
}

}  // namespace ancf

// Modal analysis (docs/theory.md §10): linearize a model about a configuration q (the reference, or a
// static equilibrium with its multipliers lambda for prestressed modes): K = tangent with load
// stiffness and the constraint Hessian, M the mass; T a null-space basis of Phi_q; solve
// T^T K T phi = omega^2 T^T M T phi: dense (Eigen's generalized self-adjoint solver) for small
// models, or shift-invert Lanczos (Spectra) for large ones, where the shifted constrained
// operator is the KKT solve [K - sigma M, G^T; G, 0][x; y] = [M b; 0] (KLU) and no null-space
// basis is formed. Modes are
// normalized to unit modal mass and classified from the split of their modal kinetic energy
// into axial, bending about the section's y and z axes, and torsion, in each body's frame.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/assembly/assembly.hpp"
#include "engine/base/names.hpp"
#include "engine/base/solve_report.hpp"

namespace ancf {

// Shares of the modal kinetic energy phi^T M phi [-].
struct EnergySplit {
  double axial = 0.0;      // motion along the beam axis
  double bending_y = 0.0;  // bending about the section's y axis (deflection along z)
  double bending_z = 0.0;  // bending about the section's z axis (deflection along y)
  double torsion = 0.0;    // rotation of the section about the axis
};

// What a mode's motion mostly is: the kind with more than half of its modal kinetic energy,
// rigid for a zero frequency, unstable for omega^2 < 0 (about a configuration past a stability
// limit: the mode grows as exp(growth_rate t)), mixed otherwise.
enum class ModeKind { kAxial, kBendingY, kBendingZ, kTorsion, kRigid, kUnstable, kMixed };
inline constexpr std::array<Named<ModeKind>, 7> kModeKindNames{{{ModeKind::kAxial, "axial"},
                                                                {ModeKind::kBendingY, "bending-y"},
                                                                {ModeKind::kBendingZ, "bending-z"},
                                                                {ModeKind::kTorsion, "torsion"},
                                                                {ModeKind::kRigid, "rigid"},
                                                                {ModeKind::kUnstable, "unstable"},
                                                                {ModeKind::kMixed, "mixed"}}};
inline std::string_view ToString(ModeKind kind) { return NameOf(kModeKindNames, kind); }

struct Mode {
  int index = 0;              // 1-based, ascending omega^2
  double omega_rad_s = 0.0;   // [rad/s] (rigid modes: the computed round-off value); an unstable
                              // mode's is negative, -sqrt(-omega^2), as ANSYS reports it
  double frequency_hz = 0.0;  // [Hz] omega / (2 pi), negative for an unstable mode
  double growth_rate = 0.0;   // [1/s] sqrt(-omega^2) of an unstable mode, else 0
  Eigen::VectorXd shape;      // full coordinates, phi^T M phi = 1
  EnergySplit energy_split;
  ModeKind kind = ModeKind::kMixed;
};

struct ModalSettings {
  int modes = 12;  // lowest modes reported, >= 1
  enum class Solver { kAuto, kDense, kSparse };
  Solver solver = Solver::kAuto;
  int dense_max_dofs = 1000;  // kAuto: dense up to this many coordinates, sparse above
  // Shift of the sparse solver [rad^2/s^2]: the modes nearest to it are found; slightly
  // negative so that K - sigma M is regular even with rigid modes.
  double shift = -1.0;
  // Spectra convergence tolerance (relative, on the Ritz values) and iteration limit.
  double tolerance = 1e-12;
  int max_iterations = 1000;
  // A mode is rigid when omega^2 <= rigid_threshold times the largest eigenvalue of the reduced
  // problem (relative, dimensionless; default 1e-12, about 1e4 eps: round-off zeros).
  double rigid_threshold = 1e-12;
};

inline constexpr std::array<Named<ModalSettings::Solver>, 3> kModalSolverNames{
    {{ModalSettings::Solver::kAuto, "auto"},
     {ModalSettings::Solver::kDense, "dense"},
     {ModalSettings::Solver::kSparse, "sparse"}}};
inline std::string_view ToString(ModalSettings::Solver solver) { return NameOf(kModalSolverNames, solver); }
// Throws InvalidParameter(key) naming the value and the choices.
inline ModalSettings::Solver ParseModalSolver(std::string_view name, std::string_view key = "solver") {
  return ValueNamed(kModalSolverNames, name, key);
}

// Throws InvalidParameter naming a setting out of range.
void Validate(const ModalSettings& settings);

struct ModalResult {
  SolveReport report;
  std::vector<Mode> modes;
};

// Frequencies [Hz] grouped by family, ascending: bending (a pair of equal frequencies, as on a
// square section, counts once: within pair_tolerance relative), torsion, axial; rigid and mixed
// modes are left out. Used to compare mode by mode with tables such as the paper's Table 1.
struct ModeFamilies {
  std::vector<double> bending;
  std::vector<double> torsion;
  std::vector<double> axial;
};
ModeFamilies GroupModes(const ModalResult& result, double pair_tolerance = 1e-6);

// Throws std::invalid_argument on bad settings (Validate) or a lambda of the wrong size; failures
// of the eigen solver are reported in report.
ModalResult ComputeModes(const Assembly& assembly, const Eigen::VectorXd& q, const Eigen::VectorXd& lambda,
                         const ModalSettings& settings = {});

}  // namespace ancf

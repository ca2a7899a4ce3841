// The fully parameterized 3-D ANCF beam element on a linearly tapered section, one kernel for
// the three taper variants of docs/theory.md §3.2 (Orzechowski & Fraczek; Shabana & Yakoub 2001).
//   Deformation gradient F = sum_k e_k D_k^T at each Gauss point, Green-Lagrange
//   E = (F^T F - C0) / 2 with C0 = F0^T F0 of the reference, St. Venant-Kirchhoff
//   S = lambda tr(E) I + 2 mu E, strain energy U = int S:E/2 dV, internal force
//   f = dU/de = int F S D^T dV, tangent K = df/de = int (D S D^T) (x) I3 dV + material part
//   w [lambda g_ik g_jl + mu ((F F^T)_ij (D D^T)_kl + g_il g_jk)] with g = F D^T (docs/theory.md §3.3).
//   Kelvin-Voigt damping adds S_d = alpha C : dE/dt to S.
// The elastic kernel works on blocks of Gauss points in structure-of-arrays form (F at a block
// with one fixed-size product, stress by array operations, the force with one more product, the
// tangent from Gram products per block), compiled per instruction set (kernel.hpp,
// kernel_isa.inc). It serves both formulations: the enhanced one (Formulation::kEnhanced)
// replaces the isotropic law by the Voigt split D0 (full rule) + Dv (beam axis) of
// material.hpp, both of the form S = Lambda tr(E) I + 2 M o E, and Kelvin-Voigt damping
// (S += alpha S(dE/dt)) in both.
// Mass M = (int rho s s^T dV) (x) I3 and gravity (int rho s dV) (x) g (docs/theory.md §4.1, 4.3).
#pragma once

#include <memory>
#include <vector>

#include "engine/base/types.hpp"
#include "engine/element/kernel.hpp"
#include "engine/element/material.hpp"
#include "engine/element/quadrature.hpp"
#include "engine/element/shape_functions.hpp"

namespace ancf {

// Green-Lagrange strain and second Piola-Kirchhoff stress (elastic part) at one point.
struct StrainStress {
  Mat3 strain;  // E [-], in the element's reference frame
  Mat3 stress;  // S [Pa]
};

// Round-off bound of BeamElement::IsTranslationOf [-].
inline constexpr double kTranslationTolerance = 1e-13;

class BeamElement {
 public:
  // e0: reference coordinates (straight or not); the reference state is stress-free. length:
  // the element's parametric length L [m] (x = xi L along the axis), the arc length of a curved
  // element; 0: the chord |r_B - r_A|, a straight element's length.
  // Throws std::invalid_argument on an invalid section, material, quadrature or a degenerate
  // reference (zero length, det J0 <= 0 at a Gauss point).
  BeamElement(const Vec24& e0, const Section& section, const Material& material, Taper taper,
              const Quadrature& quadrature = {}, Formulation formulation = Formulation::kContinuum,
              double length = 0.0);

  // Whether e0 is this element's reference translated: equal slopes and equal node B - node A,
  // to kTranslationTolerance (relative to the length for the positions).
  bool IsTranslationOf(const Vec24& e0) const;
  // The same element with the translated reference e0, sharing the precomputed Gauss-point data
  // (all of it is translation invariant; a uniform beam then keeps one copy for all its
  // elements). Throws std::invalid_argument unless IsTranslationOf(e0).
  BeamElement Translated(const Vec24& e0) const;

  // Whether the two elements share their Gauss-point data (Translated).
  bool SharesDataWith(const BeamElement& other) const { return blocks_ == other.blocks_; }

  const Vec24& reference() const { return e0_; }
  const Section& section() const { return section_; }
  const Material& material() const { return material_; }
  Taper taper() const { return taper_; }
  Formulation formulation() const { return formulation_; }
  const Quadrature& quadrature() const { return quadrature_; }
  double length() const { return length_; }                     // [m]
  double mass() const { return total_mass_; }                   // [kg]
  const Mat8& mass_block() const { return mass_block_; }        // int rho s s^T dV [kg, kg m, ...]
  const Vec8& gravity_shape() const { return gravity_shape_; }  // int rho s dV

  // M = mass_block (x) I3 [kg-based units], 24 x 24.
  void CalcMass(Mat24& M) const;
  // Q_g = gravity_shape (x) g for the acceleration g [m/s^2]; Q_g in N (N m on slopes).
  void CalcGravityForce(const Vec3& g, Vec24& Q) const;

  // Strain energy U(e) [J].
  double StrainEnergy(const Vec24& e) const;
  // Elastic internal force f = dU/de [N] (the paper's elastic force is Q_e = -f).
  void CalcInternalForce(const Vec24& e, Vec24& f) const;
  // Elastic tangent K = df/de [N/m].
  void CalcStiffness(const Vec24& e, Mat24& K) const;
  // Internal force with Kelvin-Voigt damping at velocities v: f(e) + f_d(e, v) [N]. Returns
  // the smallest det F over the Gauss points, computed on the way (<= 0: the element has
  // inverted).
  double CalcForce(const Vec24& e, const Vec24& v, Vec24& f) const;
  // H += wK * d(f + f_d)/de + wC * d(f_d)/dv (docs/theory.md §6.2 with Q = -f - f_d).
  void AddTangent(const Vec24& e, const Vec24& v, double wK, double wC, Mat24& H) const;
  // Whether AddTangent with these weights adds anything: wK != 0, or wC != 0 with damping.
  bool HasTangent(double wK, double wC) const { return wK != 0.0 || (wC != 0.0 && material_.damping > 0.0); }

  // The kernel's view of this element (kernel.hpp), valid while the element lives: for calling
  // a chosen copy of the kernel directly (its tests).
  kernel::Element KernelElement() const;

  // Strain and stress at the parametric point (xi in [0,1], eta, zeta in [-1/2, 1/2]); for the
  // enhanced formulation the stress is D0 E plus the Poisson part Dv evaluated at that point.
  StrainStress CalcStrainStress(const Vec24& e, double xi, double eta, double zeta) const;

 private:
  using PointBlock = kernel::Points<kernel::kBlockPoints>;
  using AxisBlock = kernel::Points<kernel::kAxisBlockPoints>;
  struct PointGeometry {
    Mat83 D;
    Mat3 C0;
    double det_j0;
  };
  PointGeometry Geometry(double xi, double eta, double zeta) const;
  template <int P>
  static void AddPoint(std::vector<kernel::Points<P>>& blocks, const PointGeometry& geo, double w);
  // f += force, H += wK dF/de + wC dF/dv, *U = elastic strain energy, for the non-null
  // outputs; v == nullptr: no damping. Returns the smallest det F over the Gauss points.
  double Evaluate(const Vec24& e, const Vec24* v, double wK, double wC, Vec24* f, Mat24* H, double* U = nullptr) const;
  // The law of kernel.hpp for S = Lambda tr(E) I + 2 M o E (M symmetric): the isotropic law
  // (Lambda = lambda, every M_ab = mu) and the two parts of the enhanced formulation.
  static kernel::Law MakeLaw(double lambda, const Mat3& m);

  Vec24 e0_;
  Section section_;
  Material material_;
  Taper taper_;
  Quadrature quadrature_;
  Formulation formulation_;
  double length_ = 0.0;
  double total_mass_ = 0.0;
  Mat8 mass_block_;
  Vec8 gravity_shape_;
  // Gauss-point data (shared by translated copies, see Translated).
  std::shared_ptr<const std::vector<PointBlock>> blocks_;      // the stiffness rule
  std::shared_ptr<const std::vector<AxisBlock>> axis_blocks_;  // enhanced: eta = zeta = 0 at each axial point
  // The isotropic law, or the enhanced formulation's D0 (full rule); its Dv (beam axis).
  kernel::Law law_full_, law_axis_;
  bool straight_axis_ = false;    // kernel::Element::straight_axis
  bool straight_blocks_ = false;  // kernel::Element::straight_blocks
};

}  // namespace ancf

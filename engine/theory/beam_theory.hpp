// Closed-form and quadrature references of beam theory for a straight cantilever along +x,
// clamped at x = 0, with a linearly tapered rectangular section (a along y, b along z), loaded
// at x = L by a force F and a moment M (docs/theory.md §11). Used to validate the element.
//   Bending (Euler-Bernoulli): M_z(x) = M_z + F_y (L - x), u_y(L) = int (L - x) M_z(x) / (E I_z),
//   theta_z(L) = int M_z(x) / (E I_z); about y likewise with M_y(x) = M_y - F_z (L - x),
//   u_z(L) = -int (L - x) M_y(x) / (E I_y); I_z = b a^3 / 12, I_y = a b^3 / 12.
//   Shear (Timoshenko): u_y += int F_y / (k G A), k = 10 (1 + nu) / (12 + 11 nu) (Cowper).
//   Axial: u_x = int F_x / (E A); torsion: theta_x = int M_x / (G J), J of Saint-Venant.
//   Elastica (pure M_z, inextensible): theta(s) = int_0^s M_z / (E I_z), tip
//   (int cos theta ds - L, int sin theta ds).
#pragma once

#include "engine/base/types.hpp"
#include "engine/element/material.hpp"

namespace ancf {

struct CantileverInput {
  double length = 1.0;  // [m]
  Section section;      // sides at the clamp (a0, b0) and at the tip (a1, b1) [m]
  Material material;
};

struct CantileverResponse {
  Vec3 tip_displacement = Vec3::Zero();  // [m]
  Vec3 tip_rotation = Vec3::Zero();      // rotation vector [rad]
};

// Cowper's shear correction factor of a rectangle.
double CowperShearFactor(double nu);
// Saint-Venant torsion constant of an a x b rectangle (series solution) [m^4].
double SaintVenantTorsionConstant(double a, double b);

// Linear response to tip force F [N] and moment M [N m]; shear deformation when with_shear.
CantileverResponse LinearCantilever(const CantileverInput& in, const Vec3& F, const Vec3& M, bool with_shear);
// Large-rotation response to a pure end moment M_z [N m] (the elastica).
CantileverResponse ElasticaEndMoment(const CantileverInput& in, double Mz);

}  // namespace ancf

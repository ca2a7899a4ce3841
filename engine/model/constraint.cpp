// Defaults of the constraint interface: scleronomic (Phi_t = 0), linear (no Hessian).
#include "engine/model/constraint.hpp"

namespace ancf {

void Constraint::CalcPhiT(const ConstVecRef&, const Instant&, VecRef phi_t) const { phi_t.setZero(); }

void Constraint::AddHessian(const ConstVecRef&, const ConstVecRef&, double, MatRef) const {}

}  // namespace ancf

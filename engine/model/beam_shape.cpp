// Reference shapes of beam axes: lines, arcs and curves through points (docs/theory.md, section 2.3).
#include "engine/model/beam_shape.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"

namespace ancf {
namespace {

// Two consecutive positions coincide when closer than this, relative to the curve's chord
// length [-].
constexpr double kCoincidentLimit = 1e-9;
// A y axis lies along the tangent when its part perpendicular to it is shorter than this,
// relative to its length [-].
constexpr double kAlongTangentLimit = 1e-6;
// Directions shorter than this are taken as zero [-].
constexpr double kMinDirectionNorm = 1e-12;
// The element's parametric length solves L = arc length of the Hermite piece with end tangents
// L t0, L t1; the fixed-point iteration stops at this relative change [-] (it converges in a few
// steps: the arc length depends weakly on L) or after kMaxLengthIterations.
constexpr double kLengthTolerance = 1e-14;
constexpr int kMaxLengthIterations = 100;
// Sub-steps per element of the rotation-minimizing frame (double reflection: error ~ h^4) and
// sample points per element of the curvature check.
constexpr int kFrameSteps = 32;
constexpr int kCurvatureSamples = 16;

std::string Indexed(const char* key, std::size_t i) { return std::string(key) + "[" + std::to_string(i) + "]"; }

// A cubic Hermite piece r(xi) on [0, 1] from p0 with the derivative d0 to p1 with d1.
struct Hermite {
  Vec3 p0, d0, p1, d1;
  Vec3 At(double x) const {
    return (2 * x * x * x - 3 * x * x + 1) * p0 + (x * x * x - 2 * x * x + x) * d0 + (3 * x * x - 2 * x * x * x) * p1 +
           (x * x * x - x * x) * d1;
  }
  Vec3 Derivative(double x) const {
    return (6 * x * x - 6 * x) * p0 + (3 * x * x - 4 * x + 1) * d0 + (6 * x - 6 * x * x) * p1 +
           (3 * x * x - 2 * x) * d1;
  }
  Vec3 Second(double x) const { return (12 * x - 6) * p0 + (6 * x - 4) * d0 + (6 - 12 * x) * p1 + (6 * x - 2) * d1; }
  // Arc length: 5-point Gauss-Legendre on 8 sub-intervals (exact to round-off for the smooth
  // pieces a mesh is made of).
  double Length() const {
    static constexpr std::array<double, 5> x = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                                0.9061798459386640};
    static constexpr std::array<double, 5> w = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                                0.2369268850561891, 0.2369268850561891};
    constexpr int kParts = 8;
    double sum = 0.0;
    for (int p = 0; p < kParts; ++p) {
      for (std::size_t g = 0; g < x.size(); ++g) sum += w[g] * Derivative((p + 0.5 * (1.0 + x[g])) / kParts).norm();
    }
    return sum / (2.0 * kParts);
  }
};

// The piece from p0 to p1 with unit tangents t0, t1 scaled by its own arc length L; returns L.
double PieceLength(const Vec3& p0, const Vec3& t0, const Vec3& p1, const Vec3& t1) {
  double L = (p1 - p0).norm();
  for (int k = 0; k < kMaxLengthIterations; ++k) {
    const double next = Hermite{p0, L * t0, p1, L * t1}.Length();
    const bool done = std::abs(next - L) <= kLengthTolerance * L;
    L = next;
    if (done) break;
  }
  return L;
}

// Frame (tangent, y, z) from a unit tangent and a y direction perpendicular to it.
Mat3 Frame(const Vec3& t, const Vec3& y) {
  Mat3 f;
  f.col(0) = t;
  f.col(1) = y;
  f.col(2) = t.cross(y);
  return f;
}

// y carried from (x0, t0) to (x1, t1) by the double reflection of Wang, Juettler, Zheng and Liu
// (2008), kept exactly perpendicular to t1.
Vec3 Reflect(const Vec3& x0, const Vec3& t0, const Vec3& y0, const Vec3& x1, const Vec3& t1) {
  const Vec3 v1 = x1 - x0;
  const double c1 = v1.squaredNorm();
  if (c1 == 0.0) return y0;
  const Vec3 yl = y0 - (2.0 / c1) * v1.dot(y0) * v1;
  const Vec3 tl = t0 - (2.0 / c1) * v1.dot(t0) * v1;
  const Vec3 v2 = t1 - tl;
  const double c2 = v2.squaredNorm();
  Vec3 y = c2 == 0.0 ? yl : Vec3(yl - (2.0 / c2) * v2.dot(yl) * v2);
  y -= y.dot(t1) * t1;
  return y.normalized();
}

// Unit tangents of the C1 spline through p: at node i the derivative of the parabola through
// nodes i-1, i, i+1 in chord-length parameter (at the ends, through the first or last three;
// two points: the chord).
std::vector<Vec3> SplineTangents(const std::vector<Vec3>& p) {
  const std::size_t n = p.size();
  std::vector<Vec3> t(n);
  if (n == 2) {
    t[0] = t[1] = (p[1] - p[0]).normalized();
    return t;
  }
  // Derivative at parameter s of the parabola through (0, a), (h1, b), (h1 + h2, c).
  auto parabola = [](const Vec3& a, const Vec3& b, const Vec3& c, double h1, double h2, double s) {
    const Vec3 d1 = (b - a) / h1, d2 = (c - b) / h2;
    const Vec3 second = 2.0 * (d2 - d1) / (h1 + h2);
    return Vec3(d1 + second * (s - 0.5 * h1));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t m = std::clamp<std::size_t>(i, 1, n - 2);  // middle of the three points
    const double h1 = (p[m] - p[m - 1]).norm(), h2 = (p[m + 1] - p[m]).norm();
    const double s = i < m ? 0.0 : i > m ? h1 + h2 : h1;
    t[i] = parabola(p[m - 1], p[m], p[m + 1], h1, h2, s).normalized();
  }
  return t;
}

// Half the section's larger side over the part [x0, x1] of the length (the taper is linear).
double HalfSide(const Section& section, double x0, double x1) {
  return 0.5 * std::max({section.a(x0), section.b(x0), section.a(x1), section.b(x1)});
}

// Throws unless the section (half its larger side) fits inside the curvature of piece e, which
// spans [x0, x1] of the length.
void CheckCurvature(const Hermite& piece, int e, double x0, double x1, const Section& section) {
  const double half = HalfSide(section, x0, x1);
  double kappa = 0.0;
  for (int k = 0; k <= kCurvatureSamples; ++k) {
    const double x = static_cast<double>(k) / kCurvatureSamples;
    const Vec3 d = piece.Derivative(x);
    kappa = std::max(kappa, d.cross(piece.Second(x)).norm() / std::pow(d.norm(), 3));
  }
  if (!(kappa * half < 1.0)) {
    throw InvalidParameter("shape", "shape: the curvature radius " + FormatNumber(1.0 / kappa) + " m in element " +
                                        std::to_string(e) + " is below half the section's larger side (" +
                                        FormatNumber(half) + " m): the section must fit inside the curvature");
  }
}

ShapeNodes Line(const Vec3& start, const Vec3& axis, const Vec3& y, double length, int elements) {
  ShapeNodes s;
  for (int i = 0; i <= elements; ++i) {
    const double x = length * i / elements;
    s.positions.push_back(start + x * axis);
    s.frames.push_back(Frame(axis, y));
    s.arc.push_back(x);
    if (i > 0) s.lengths.push_back(length / elements);
  }
  return s;
}

ShapeNodes Arc(const BeamShape& a, const Vec3& start, const Vec3& axis, const Vec3& y, int elements,
               const Section& section) {
  // The section must fit inside the curvature: half its larger side below the radius at every
  // element (else the inner fibres fold over, det J0 <= 0).
  for (int e = 0; e < elements; ++e) {
    const double half = HalfSide(section, static_cast<double>(e) / elements, static_cast<double>(e + 1) / elements);
    if (!(a.radius > half)) {
      throw InvalidParameter("shape.radius", "shape.radius = " + FormatNumber(a.radius) +
                                                 " m: must exceed half the section's larger side (" +
                                                 FormatNumber(half) + " m at element " + std::to_string(e) + ")");
    }
  }
  // Nodes equally spaced by arc length, the start frame turned about the normal by s / R
  // (the centre is start + R (normal x axis)).
  ShapeNodes s;
  s.closed = std::abs(a.angle - 2.0 * std::numbers::pi) <= kClosedArcTolerance * a.angle;
  if (s.closed) {
    // A ring: its last element ends on its first node, where the section must match.
    RequireCount(elements >= 3, "elements", elements, ">= 3 for a closed ring (shape.angle = 2 pi)");
    if (section.a0 != section.a1 || section.b0 != section.b1) {
      throw InvalidParameter("section",
                             "section: a closed ring (shape.angle = 2 pi) must not taper (a0 = a1, b0 = b1): "
                             "its ends meet at one node");
    }
  }
  const double length = a.radius * a.angle;
  const Vec3 inward = a.normal.cross(axis);
  const Mat3 frame = Frame(axis, y);
  for (int i = 0; i <= elements; ++i) {
    const double x = length * i / elements, theta = x / a.radius;
    s.arc.push_back(x);
    if (i > 0) s.lengths.push_back(length / elements);
    if (s.closed && i == elements) break;
    s.positions.push_back(start + a.radius * (1.0 - std::cos(theta)) * inward + a.radius * std::sin(theta) * axis);
    s.frames.push_back(Eigen::AngleAxisd(theta, a.normal).toRotationMatrix() * frame);
  }
  return s;
}

ShapeNodes Curve(const BeamShape& c, const Vec3& y_start, int elements, const Section& section) {
  const std::vector<Vec3>& p = c.positions;
  const std::size_t n = p.size();
  RequireCount(n >= 2, "shape.positions", static_cast<long long>(n), "at least 2 (the number of points)");
  RequireCount(static_cast<std::size_t>(elements) + 1 == n, "elements", elements,
               "one less than the shape's positions (" + std::to_string(n) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    if (!p[i].allFinite()) {
      throw InvalidParameter(Indexed("shape.positions", i),
                             Indexed("shape.positions", i) + " = " + FormatVector(p[i]) + " m: must be finite");
    }
  }
  double chord = 0.0;
  for (std::size_t i = 1; i < n; ++i) chord += (p[i] - p[i - 1]).norm();
  for (std::size_t i = 1; i < n; ++i) {
    if (!((p[i] - p[i - 1]).norm() > kCoincidentLimit * chord)) {
      throw InvalidParameter(Indexed("shape.positions", i), Indexed("shape.positions", i) + " = " + FormatVector(p[i]) +
                                                                " m: coincides with positions[" +
                                                                std::to_string(i - 1) + "]");
    }
  }
  // Unit tangents, given or from the spline.
  const bool given = !c.tangents.empty();
  RequireCount(!given || c.tangents.size() == n, "shape.tangents", static_cast<long long>(c.tangents.size()),
               "one per position (" + std::to_string(n) + ")");
  std::vector<Vec3> t = given ? c.tangents : SplineTangents(p);
  for (std::size_t i = 0; i < n; ++i) {
    if (!t[i].allFinite() || !(t[i].norm() > kMinDirectionNorm)) {
      throw InvalidParameter(Indexed("shape.tangents", i), Indexed("shape.tangents", i) + " = " + FormatVector(t[i]) +
                                                               ": must be a nonzero finite direction");
    }
    t[i].normalize();
  }
  // No piece may turn back: each end tangent points along the chord, and the two agree.
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3 chord_i = p[i + 1] - p[i];
    if (t[i].dot(chord_i) <= 0.0 || t[i + 1].dot(chord_i) <= 0.0 || t[i].dot(t[i + 1]) <= 0.0) {
      const std::string key = given ? Indexed("shape.tangents", i + 1) : Indexed("shape.positions", i + 1);
      throw InvalidParameter(key, key + ": the curve reverses between nodes " + std::to_string(i) + " and " +
                                      std::to_string(i + 1) + " (tangents " + FormatVector(t[i]) + " and " +
                                      FormatVector(t[i + 1]) + ", chord " + FormatVector(chord_i) +
                                      "): the tangents must point along the chord and turn by less than 90 degrees");
    }
  }
  ShapeNodes s;
  s.positions = p;
  s.arc.push_back(0.0);
  std::vector<Hermite> pieces;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double L = PieceLength(p[i], t[i], p[i + 1], t[i + 1]);
    s.lengths.push_back(L);
    s.arc.push_back(s.arc.back() + L);
    pieces.push_back(Hermite{p[i], L * t[i], p[i + 1], L * t[i + 1]});
  }
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    CheckCurvature(pieces[i], static_cast<int>(i), s.arc[i] / s.arc.back(), s.arc[i + 1] / s.arc.back(), section);
  }
  // Section directions: given (made perpendicular to the tangent) or carried along the curve.
  RequireCount(c.y_axes.empty() || c.y_axes.size() == n, "shape.y_axes", static_cast<long long>(c.y_axes.size()),
               "one per position (" + std::to_string(n) + ")");
  Vec3 y = y_start - y_start.dot(t[0]) * t[0];
  if (c.y_axes.empty() && !(y.norm() > kAlongTangentLimit)) {
    throw InvalidParameter("y_axis", "y_axis = " + FormatVector(y_start) + " is along the curve's first tangent " +
                                         FormatVector(t[0]) + ": must not be (or give shape.y_axes)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!c.y_axes.empty()) {
      const Vec3& g = c.y_axes[i];
      y = g - g.dot(t[i]) * t[i];
      if (!g.allFinite() || !(y.norm() > kAlongTangentLimit * g.norm())) {
        throw InvalidParameter(Indexed("shape.y_axes", i), Indexed("shape.y_axes", i) + " = " + FormatVector(g) +
                                                               ": must be a finite direction not along the tangent " +
                                                               FormatVector(t[i]));
      }
    } else if (i > 0) {
      const Hermite& piece = pieces[i - 1];
      for (int k = 1; k <= kFrameSteps; ++k) {
        const double x0 = static_cast<double>(k - 1) / kFrameSteps, x1 = static_cast<double>(k) / kFrameSteps;
        const Vec3 t1 = k == kFrameSteps ? t[i] : Vec3(piece.Derivative(x1).normalized());
        y = Reflect(piece.At(x0), piece.Derivative(x0).normalized(), y, piece.At(x1), t1);
      }
    }
    s.frames.push_back(Frame(t[i], y.normalized()));
  }
  return s;
}

}  // namespace

ShapeNodes DiscretizeShape(const BeamShape& shape, const Vec3& start, const Vec3& axis, const Vec3& y, double length,
                           int elements, const Section& section) {
  switch (shape.kind) {
    case BeamShape::Kind::kArc: return Arc(shape, start, axis, y, elements, section);
    case BeamShape::Kind::kNodes: return Curve(shape, y, elements, section);
    case BeamShape::Kind::kLine: break;
  }
  return Line(start, axis, y, length, elements);
}

}  // namespace ancf

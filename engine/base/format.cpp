// Shortest round-trip formatting through std::to_chars.
#include "engine/base/format.hpp"

#include <charconv>
#include <cmath>

namespace ancf {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, r.ptr);
}

std::string FormatRounded(double value, int digits) {
  if (!std::isfinite(value)) return FormatNumber(value);
  char buffer[32];
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, digits);
  double rounded = value;
  std::from_chars(buffer, r.ptr, rounded);
  return FormatNumber(rounded);
}

std::string FormatVector(const Vec3& v) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "(" + std::string&&.
  std::string text(1, '(');
  text += FormatNumber(v.x());
  text += ',';
  text += FormatNumber(v.y());
  text += ',';
  text += FormatNumber(v.z());
  text += ')';
  return text;
}

}  // namespace ancf

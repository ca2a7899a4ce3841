// Number formatting for messages and summaries: the shortest text that reads back as the same
// double ("0.03", "2.1e+11", "nan"), and vectors as "(x,y,z)".
#pragma once

#include <string>

#include "engine/base/types.hpp"

namespace ancf {

std::string FormatNumber(double value);
// value rounded to digits significant digits, then as FormatNumber writes it ("3.2e+02", "0.02"),
// for messages and logs.
std::string FormatRounded(double value, int digits = 3);
// "(x,y,z)" with each entry as FormatNumber writes it.
std::string FormatVector(const Vec3& v);

}  // namespace ancf

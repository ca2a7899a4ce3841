// Number formatting for messages and summaries: the shortest text that reads back as the same
// double ("0.03", "2.1e+11", "nan").
#pragma once

#include <string>

namespace ancf {

std::string FormatNumber(double value);

}  // namespace ancf

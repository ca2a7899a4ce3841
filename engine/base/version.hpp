// Version of the ancfdae library and executables (set from the CMake project version).
#pragma once

#include <string_view>

namespace ancf {

inline constexpr std::string_view kVersion = ANCFDAE_VERSION_STRING;

}  // namespace ancf

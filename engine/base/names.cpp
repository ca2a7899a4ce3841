// Joining names for messages (see names.hpp).
#include "engine/base/names.hpp"

namespace ancf {

std::string JoinNames(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace ancf

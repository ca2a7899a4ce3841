// Parameter checks (see errors.hpp).
#include "engine/base/errors.hpp"

#include <cmath>

#include "engine/base/format.hpp"
#include "engine/base/names.hpp"

namespace ancf {

void RequireParameter(bool ok, std::string_view key, double value, std::string_view unit, std::string_view requirement,
                      bool allow_infinite) {
  if (ok && (std::isfinite(value) || (allow_infinite && std::isinf(value)))) return;
  std::string message(key);
  message += " = ";
  message += FormatNumber(value);
  if (!unit.empty()) {
    message += " ";
    message += unit;
  }
  message += ": must be ";
  message += requirement;
  throw InvalidParameter(std::string(key), message);
}

void RequireCount(bool ok, std::string_view key, long long value, std::string_view requirement) {
  if (ok) return;
  std::string message(key);
  message += " = ";
  message += std::to_string(value);
  message += ": must be ";
  message += requirement;
  throw InvalidParameter(std::string(key), message);
}

void WithinObject(std::string_view object, const std::function<void()>& check) {
  try {
    check();
  } catch (const InvalidParameter& e) {
    std::string key(object);
    if (!e.key().empty()) {
      if (e.key().front() != '[') key += ".";
      key += e.key();
    }
    throw InvalidParameter(key, e.what());
  }
}

std::string JoinNames(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace ancf

// Parameter checks (see errors.hpp).
#include "engine/base/errors.hpp"

#include <cmath>

#include "engine/base/format.hpp"

namespace ancf {

void RequireLabelled(bool ok, std::string_view label, std::string_view key, double value, std::string_view unit,
                     std::string_view requirement) {
  if (ok && std::isfinite(value)) return;
  std::string message(label);
  if (!message.empty()) message += " ";
  message += key;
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

void RequireParameter(bool ok, std::string_view key, double value, std::string_view unit, std::string_view requirement,
                      bool allow_infinite) {
  if (ok && allow_infinite && std::isinf(value)) return;
  RequireLabelled(ok, "", key, value, unit, requirement);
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

}  // namespace ancf

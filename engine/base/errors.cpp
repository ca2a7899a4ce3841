// Parameter checks (see errors.hpp).
#include "engine/base/errors.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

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

void RequireDenseFits(std::string_view key, long long n, int matrices, std::string_view what,
                      std::string_view alternative) {
  const double bytes = static_cast<double>(matrices) * static_cast<double>(n) * static_cast<double>(n) * 8.0;
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return;  // unknown: let the allocation decide
  const double memory = static_cast<double>(pages) * static_cast<double>(page_size);
  if (bytes <= memory) return;
  char amounts[64];
  std::snprintf(amounts, sizeof amounts, "%.3g GB, more than the %.3g GB", bytes / 1e9, memory / 1e9);
  const std::string size = std::to_string(n) + " x " + std::to_string(n);
  std::string message(key);
  message += " = dense: " + std::string(what) + " as " +
             (matrices == 1 ? "a dense " + size + " matrix needs "
                            : std::to_string(matrices) + " dense " + size + " matrices needs ") +
             amounts + " of memory of this machine; use " + std::string(alternative);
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

// Bad input (docs/reliability.md): a std::invalid_argument whose message names the parameter,
// its value and unit and what it must be ("a0 = 0 m: must be > 0"). InvalidParameter also carries
// the parameter's key relative to the object checked ("a0", "section.a0", "quadrature[0]"), the
// key a model file uses for it, so that a reader can prefix the message with the JSON path of the
// offending value itself. Ranges are checked by the engine's Validate functions; a model-file
// reader checks types and names and prefixes the engine's messages.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ancf {

class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(std::string key, const std::string& message)
      : std::invalid_argument(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// Throws InvalidParameter(key, "<key> = <value>[ <unit>]: must be <requirement>") unless ok;
// a non-finite value fails too unless allow_infinite (a bound whose default is none). unit may
// be empty.
void RequireParameter(bool ok, std::string_view key, double value, std::string_view unit, std::string_view requirement,
                      bool allow_infinite = false);
// The same with a label in front of the key ("time step dt = 0 s: must be ...").
void RequireLabelled(bool ok, std::string_view label, std::string_view key, double value, std::string_view unit,
                     std::string_view requirement);
// The same for an integer parameter.
void RequireCount(bool ok, std::string_view key, long long value, std::string_view requirement);

// Throws InvalidParameter(key, "<key> = dense: <what> as a dense n x n matrix needs X GB, more
// than the Y GB of memory of this machine; use <alternative>") when `matrices` dense n x n
// matrices do not fit in its physical memory: a request that cannot succeed is bad input,
// refused before any allocation.
void RequireDenseFits(std::string_view key, long long n, int matrices, std::string_view what,
                      std::string_view alternative);

// Runs check; an InvalidParameter it throws gets "<object>." in front of its key (its message is
// kept), so a nested object's keys read as the enclosing object's ("section" + "a0").
void WithinObject(std::string_view object, const std::function<void()>& check);

}  // namespace ancf

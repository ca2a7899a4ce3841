// Strict reading of JSON objects for model files (docs/model-format.md): every key known, every
// value typed, each message prefixed by the JSON path of the value ("bodies[1].length: ..."):
// "<path>: <value> is <type>, expected <what>", "<path>: unknown key (expected one of: ...)",
// "<path>: missing key '<key>' (<what>)". Ranges are the engine's: Prefixed puts the path of the
// offending key in front of the engine's own message.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/base/types.hpp"

namespace ancf::json_io {

using nlohmann::json;
// The writer keeps the keys in the order of docs/model-format.md.
using ojson = nlohmann::ordered_json;

// Throws std::invalid_argument "<path>: <problem>".
[[noreturn]] void Fail(const std::string& path, const std::string& problem);
// "<value> is <its type>, expected <expected>" at path.
[[noreturn]] void FailType(const std::string& path, const json& v, const std::string& expected);

// "path.key" and "path[i]" (the top level has the empty path).
std::string Child(const std::string& path, std::string_view key);
std::string Item(const std::string& path, std::size_t i);

// Runs f; an InvalidParameter it throws gets "<path>.<its key>: " in front, any other
// std::invalid_argument "<path>: ".
void Prefixed(const std::string& path, const std::function<void()>& f);

// An object at a path whose keys must all be among the allowed ones.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string path, const std::vector<std::string_view>& allowed);

  const std::string& path() const { return path_; }
  std::string Path(std::string_view key) const { return Child(path_, key); }
  bool Has(std::string_view key) const { return j_.contains(key); }

  // The value of a required key.
  const json& Required(std::string_view key, std::string_view what) const;
  // Typed values; absent keys take the fallback when there is one, else are an error.
  double Number(std::string_view key, std::string_view unit, std::optional<double> fallback = {}) const;
  int Integer(std::string_view key, std::optional<int> fallback = {}) const;
  long Long(std::string_view key, long fallback) const;
  bool Boolean(std::string_view key, bool fallback) const;
  std::string String(std::string_view key, std::optional<std::string> fallback = {}) const;
  // A string that must be one of choices.
  std::string Choice(std::string_view key, const std::vector<std::string_view>& choices,
                     std::optional<std::string> fallback = {}) const;
  // An array of numbers (at least one).
  std::vector<double> Numbers(std::string_view key, std::string_view unit) const;
  // An array of 3 numbers.
  Vec3 Vector(std::string_view key, std::string_view unit, std::optional<Vec3> fallback = {}) const;
  // An array of 3-vectors (an absent optional one is empty).
  std::vector<Vec3> Vectors(std::string_view key, std::string_view unit, bool required) const;
  // An array (an absent optional one is empty).
  const json& Array(std::string_view key, bool required, std::string_view what) const;

 private:
  const json& j_;
  std::string path_;
};

// The string at key of object j, one of choices, read before the other keys are checked (the
// choice decides which keys are allowed).
std::string PeekChoice(const json& j, const std::string& path, std::string_view key,
                       const std::vector<std::string_view>& choices, std::optional<std::string> fallback = {});

// JSON text parsed with duplicate keys and nesting deeper than 64 levels rejected (nlohmann keeps
// the last of two keys silently; far deeper text would overflow the stack where a value is
// printed). Errors are std::invalid_argument "invalid JSON: ...".
json ParseText(const std::string& text);

ojson Values(const Vec3& v);

// Overrides of a model's values by JSON path ("materials[0].E", "analysis.t_end"): the path's
// keys and indices must exist down to the last one, whose key may be new in an existing object
// (the strict reader then rejects an unknown key by its path). Throws std::invalid_argument
// "<path>: <problem>" for a malformed path, a missing key or index, or a value that is not an
// object or array where the path goes on.
void ApplyOverride(json& root, const std::string& path, const json& value);
// "PATH=VALUE" (the --set syntax) as its path and value: VALUE is JSON text (a number, true,
// [1,2,3], "text") or else a plain string (hht). Throws std::invalid_argument naming option and
// text when there is no '=' or no path.
std::pair<std::string, json> ParseOverride(const std::string& text, const std::string& option);

}  // namespace ancf::json_io

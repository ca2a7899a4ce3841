// Strict JSON reading (see json_reader.hpp).
#include "engine/io/json_reader.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "engine/base/errors.hpp"
#include "engine/base/format.hpp"
#include "engine/base/names.hpp"

namespace ancf::json_io {
namespace {

// Longest excerpt of an offending value quoted in a message [characters].
constexpr std::size_t kMaxShown = 60;
// Deepest nesting of arrays and objects accepted in a file (the format needs 4 levels,
// bodies[i].section).
constexpr int kMaxJsonDepth = 64;

std::string TypeName(const json& v) {
  switch (v.type()) {
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::null: return "null";
    case json::value_t::number_float: return "a number";
    default: return "an integer";
  }
}

// The offending value as it appears in the file, shortened.
std::string Shown(const json& v) {
  std::string text = v.is_number_float() ? FormatNumber(v.get<double>()) : v.dump();
  if (text.size() > kMaxShown) text = text.substr(0, kMaxShown) + "...";
  return text;
}

}  // namespace

void Fail(const std::string& path, const std::string& problem) {
  std::string message = path;
  message += ": ";
  message += problem;
  throw std::invalid_argument(message);
}

void FailType(const std::string& path, const json& v, const std::string& expected) {
  std::string problem = Shown(v);
  problem += " is ";
  problem += TypeName(v);
  problem += ", expected ";
  problem += expected;
  Fail(path, problem);
}

std::string Child(const std::string& path, std::string_view key) {
  std::string out = path;
  if (!out.empty() && !key.empty() && key.front() != '[') out += ".";
  out += key;
  return out;
}

std::string Item(const std::string& path, std::size_t i) {
  std::string out = path;
  out += "[";
  out += std::to_string(i);
  out += "]";
  return out;
}

void Prefixed(const std::string& path, const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidParameter& e) {
    Fail(Child(path, e.key()), e.what());
  } catch (const std::invalid_argument& e) {
    Fail(path, e.what());
  }
}

ObjectReader::ObjectReader(const json& j, std::string path, const std::vector<std::string_view>& allowed)
    : j_(j), path_(std::move(path)) {
  if (!j.is_object()) FailType(path_.empty() ? std::string("(top level)") : path_, j, "an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end()) {
      Fail(Child(path_, it.key()), "unknown key (expected one of: " + JoinNames(allowed) + ")");
    }
  }
}

const json& ObjectReader::Required(std::string_view key, std::string_view what) const {
  auto it = j_.find(key);
  if (it == j_.end()) {
    std::string problem = "missing key '";
    problem += key;
    problem += "' (";
    problem += what;
    problem += ")";
    Fail(path_.empty() ? std::string("(top level)") : path_, problem);
  }
  return *it;
}

double ObjectReader::Number(std::string_view key, std::string_view unit, std::optional<double> fallback) const {
  std::string expected = "a number";
  if (!unit.empty()) {
    expected += " [";
    expected += unit;
    expected += "]";
  }
  if (!Has(key) && fallback) return *fallback;
  const json& v = Required(key, expected);
  if (!v.is_number()) FailType(Path(key), v, expected);
  return v.get<double>();
}

int ObjectReader::Integer(std::string_view key, std::optional<int> fallback) const {
  if (!Has(key) && fallback) return *fallback;
  const json& v = Required(key, "an integer");
  if (!v.is_number_integer()) FailType(Path(key), v, "an integer");
  const long long value = v.get<long long>();
  if (value < -2147483647LL || value > 2147483647LL) FailType(Path(key), v, "an integer of at most 9 digits");
  return static_cast<int>(value);
}

long ObjectReader::Long(std::string_view key, long fallback) const {
  if (!Has(key)) return fallback;
  const json& v = j_.at(key);
  if (!v.is_number_integer()) FailType(Path(key), v, "an integer");
  return v.get<long>();
}

bool ObjectReader::Boolean(std::string_view key, bool fallback) const {
  if (!Has(key)) return fallback;
  const json& v = j_.at(key);
  if (!v.is_boolean()) FailType(Path(key), v, "true or false");
  return v.get<bool>();
}

std::string ObjectReader::String(std::string_view key, std::optional<std::string> fallback) const {
  if (!Has(key) && fallback) return *fallback;
  const json& v = Required(key, "a string");
  if (!v.is_string()) FailType(Path(key), v, "a string");
  return v.get<std::string>();
}

std::string ObjectReader::Choice(std::string_view key, const std::vector<std::string_view>& choices,
                                 std::optional<std::string> fallback) const {
  const std::string expected = "one of: " + JoinNames(choices);
  if (!Has(key) && fallback) return *fallback;
  const json& v = Required(key, expected);
  if (!v.is_string()) FailType(Path(key), v, expected);
  const std::string s = v.get<std::string>();
  if (std::find(choices.begin(), choices.end(), s) == choices.end())
    Fail(Path(key), "'" + s + "', expected " + expected);
  return s;
}

std::vector<double> ObjectReader::Numbers(std::string_view key, std::string_view unit) const {
  std::string expected = "an array of numbers [";
  expected += unit;
  expected += "]";
  const json& v = Required(key, expected);
  if (!v.is_array() || v.empty()) FailType(Path(key), v, expected);
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) FailType(Item(Path(key), i), v[i], "a number");
    out.push_back(v[i].get<double>());
  }
  return out;
}

Vec3 ObjectReader::Vector(std::string_view key, std::string_view unit, std::optional<Vec3> fallback) const {
  std::string expected = "an array of 3 numbers [";
  expected += unit;
  expected += "]";
  if (!Has(key) && fallback) return *fallback;
  const json& v = Required(key, expected);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
    FailType(Path(key), v, expected);
  }
  return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

std::vector<Vec3> ObjectReader::Vectors(std::string_view key, std::string_view unit, bool required) const {
  const std::string expected = "an array of 3 numbers [" + std::string(unit) + "]";
  std::vector<Vec3> out;
  const json& a = Array(key, required, "an array of [x, y, z] [" + std::string(unit) + "]");
  for (std::size_t i = 0; i < a.size(); ++i) {
    const json& v = a[i];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
      FailType(Item(Path(key), i), v, expected);
    }
    out.emplace_back(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }
  return out;
}

const json& ObjectReader::Array(std::string_view key, bool required, std::string_view what) const {
  static const json kEmpty = json::array();
  if (!Has(key) && !required) return kEmpty;
  const json& v = Required(key, what);
  if (!v.is_array()) FailType(Path(key), v, std::string(what));
  return v;
}

std::string PeekChoice(const json& j, const std::string& path, std::string_view key,
                       const std::vector<std::string_view>& choices, std::optional<std::string> fallback) {
  if (!j.is_object()) FailType(path, j, "an object");
  std::vector<std::string_view> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  keys.push_back(key);
  return ObjectReader(j, path, keys).Choice(key, choices, std::move(fallback));
}

json ParseText(const std::string& text) {
  // One key set per open object; nesting bounded while parsing.
  std::vector<std::set<std::string>> open;
  const json::parser_callback_t check = [&open](int depth, json::parse_event_t event, json& parsed) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth) {
      throw std::invalid_argument("invalid JSON: arrays and objects nested more than " + std::to_string(kMaxJsonDepth) +
                                  " levels deep (a model file needs 4)");
    }
    if (event == json::parse_event_t::object_start) open.emplace_back();
    if (event == json::parse_event_t::object_end && !open.empty()) open.pop_back();
    if (event == json::parse_event_t::key && !open.empty() && !open.back().insert(parsed.get<std::string>()).second) {
      throw std::invalid_argument("invalid JSON: duplicate key '" + parsed.get<std::string>() + "'");
    }
    return true;
  };
  try {
    return json::parse(text, check);
  } catch (const json::exception& e) {
    // Syntax errors, and numbers out of the double range ("1e400": out_of_range.406).
    std::string message = "invalid JSON: ";
    message += e.what();
    throw std::invalid_argument(message);
  }
}

ojson Values(const Vec3& v) { return ojson::array({v.x(), v.y(), v.z()}); }

void ApplyOverride(json& root, const std::string& path, const json& value) {
  // Segments: a key (up to '.', '[' or the end) or an index "[i]"; the path so far names each
  // in messages.
  json* at = &root;
  std::string done;
  std::size_t i = 0;
  if (path.empty()) Fail("(empty path)", "expected a JSON path such as materials[0].E");
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      const std::string digits = close == std::string::npos ? "" : path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) {
        Fail(path, "malformed index after '" + done + "' (expected [N], N = 0, 1, ...)");
      }
      const std::size_t index = std::stoul(digits);
      if (!at->is_array()) {
        Fail(done.empty() ? "(top level)" : done, "is not an array, so it has no item [" + digits + "]");
      }
      if (index >= at->size()) {
        Fail(Item(done, index), "no such item (" + done + " has " + std::to_string(at->size()) + ")");
      }
      done = Item(done, index);
      at = &(*at)[index];
      i = close + 1;
      if (i < path.size() && path[i] != '.' && path[i] != '[') Fail(path, "expected '.' or '[' after '" + done + "'");
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) Fail(path, "ends with '.'");
      }
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty()) Fail(path, "empty key after '" + done + "'");
    if (!at->is_object()) Fail(done.empty() ? path : done, "is not an object, so it has no key '" + key + "'");
    const std::string next = Child(done, key);
    i = end == std::string::npos ? path.size() : end;
    const bool last = i == path.size();
    if (!at->contains(key) && !last) Fail(next, "no such key in the model");
    done = next;
    at = &(*at)[key];
    if (i < path.size() && path[i] == '.') {
      ++i;
      if (i == path.size()) Fail(path, "ends with '.'");
    }
  }
  *at = value;
}

std::pair<std::string, json> ParseOverride(const std::string& text, const std::string& option) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument(option + " " + text + ": expected PATH=VALUE, such as materials[0].E=2e8");
  }
  const std::string value = text.substr(eq + 1);
  json parsed;
  try {
    parsed = ParseText(value);  // nesting and duplicate keys bounded as in model files
  } catch (const std::invalid_argument&) {
    parsed = value;  // a plain word (hht, klu) is a string
  }
  return {text.substr(0, eq), parsed};
}

}  // namespace ancf::json_io

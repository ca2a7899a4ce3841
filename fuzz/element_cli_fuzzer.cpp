// libFuzzer target: the `element` executable's command line (scenarios/element/element.hpp, the
// same option setup as its main()). Each line of the input is one argument after the program
// name (a NUL byte also ends an argument). The fuzzer parses, then runs the element computation
// (one element's matrices: microseconds); it never writes files (--json and --vtk are parsed
// only). Bad input must end in a CLI11 parse error or a std::invalid_argument (exit 2 in the
// executable); anything else is a finding: another exception (exit 3, "solver failure", for bad
// input), a crash, a sanitizer report, a hang, or a non-finite number in the output.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/element/element.hpp"

namespace {

[[noreturn]] void Finding(const std::string& what, const std::vector<std::string>& args) {
  std::cerr << "fuzz_element_cli: " << what << "\n  command line:";
  for (const std::string& a : args) std::cerr << " '" << a << "'";
  std::cerr << "\n";
  std::abort();
}

// The first non-finite number in j, as its JSON path; empty when all are finite.
std::string NonFinite(const nlohmann::json& j, const std::string& path) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? std::string() : path;
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string found = NonFinite(j[i], path + "[" + std::to_string(i) + "]");
      if (!found.empty()) return found;
    }
  }
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string found = NonFinite(it.value(), path + "." + it.key());
      if (!found.empty()) return found;
    }
  }
  return std::string();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"element"};
  std::string current;
  for (std::size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n' || c == '\0') {
      args.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!current.empty()) args.push_back(current);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());

  CLI::App app{"Matrices of one tapered ANCF beam element, as JSON", "element"};
  ancf::element_cli::Options options;
  ancf::element_cli::AddOptions(app, options);
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
    const ancf::element_cli::Result result = ancf::element_cli::Compute(options);
    const std::string bad = NonFinite(result.json, "");
    if (!bad.empty()) Finding("non-finite number in the output at " + bad, args);
  } catch (const CLI::ParseError&) {
    return 0;  // includes --help and --version, which exit 0 in the executable
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const std::exception& e) {
    Finding(std::string("not a bad-input error (the executable would exit 3): ") + e.what(), args);
  }
  return 0;
}

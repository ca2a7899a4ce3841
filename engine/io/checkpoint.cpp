// Checkpoint files (see checkpoint.hpp).
#include "engine/io/checkpoint.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/io/output_file.hpp"

namespace ancf {
namespace {

constexpr int kCheckpointVersion = 1;

nlohmann::json Vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Eigen::VectorXd VectorOf(const nlohmann::json& j) {
  const std::vector<double> values = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

IntegratorStats ReadStats(const nlohmann::json& j) {
  IntegratorStats s;
  s.steps = j.at("steps").get<long>();
  s.residual_evaluations = j.at("residual_evaluations").get<long>();
  s.jacobian_evaluations = j.at("jacobian_evaluations").get<long>();
  s.newton_iterations = j.at("newton_iterations").get<long>();
  s.error_test_failures = j.at("error_test_failures").get<long>();
  s.convergence_failures = j.at("convergence_failures").get<long>();
  s.last_step = j.at("last_step").get<double>();
  s.last_order = j.at("last_order").get<int>();
  return s;
}

}  // namespace

nlohmann::json StatsJson(const IntegratorStats& s) {
  return {{"steps", s.steps},
          {"residual_evaluations", s.residual_evaluations},
          {"jacobian_evaluations", s.jacobian_evaluations},
          {"newton_iterations", s.newton_iterations},
          {"error_test_failures", s.error_test_failures},
          {"convergence_failures", s.convergence_failures},
          {"last_step", s.last_step},
          {"last_order", s.last_order}};
}

std::string ModelHash(const ModelFile& file) {
  ModelFile identity = file;
  identity.outputs = OutputEntry{};
  identity.analysis.dynamic.max_seconds = DynamicSettings{}.max_seconds;
  identity.analysis.dynamic.max_steps = DynamicSettings{}.max_steps;
  identity.analysis.statics.max_seconds = StaticSettings{}.max_seconds;
  identity.analysis.statics.max_steps = StaticSettings{}.max_steps;
  const std::string text = WriteModelFile(identity).dump();
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

void WriteCheckpoint(const std::string& path, const std::string& option, const Checkpoint& c,
                     const std::string& model_hash) {
  const RunState& s = c.state;
  const nlohmann::json j = {
      {"checkpoint", kCheckpointVersion},
      {"model_hash", model_hash},
      {"t", s.t},
      {"next_output", s.next_output},
      {"sample_count", s.sample_count},
      {"q", Vector(s.q)},
      {"v", Vector(s.v)},
      {"lambda", Vector(s.lambda)},
      {"qdd", Vector(s.qdd)},
      {"a", Vector(s.a)},
      {"h_run", s.h_run},
      {"successes", s.successes},
      {"stats", StatsJson(s.stats)},
      {"start", {{"position_move", s.start.position_move}, {"velocity_change", s.start.velocity_change}}},
      {"extra", c.extra}};
  WriteOutput(path, j.dump() + "\n", option);
}

Checkpoint ReadCheckpoint(const std::string& path, const std::string& option, const std::string& model_hash) {
  const auto bad = [&](const std::string& why) { return std::invalid_argument(option + " " + path + ": " + why); };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw bad("cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  Checkpoint c;
  try {
    const nlohmann::json j = nlohmann::json::parse(text.str());
    if (!j.is_object() || j.value("checkpoint", 0) != kCheckpointVersion) throw bad("not a checkpoint of this version");
    if (j.at("model_hash").get<std::string>() != model_hash) {
      throw bad("a checkpoint of another model or analysis (model hash " + j.at("model_hash").get<std::string>() +
                ", this run's " + model_hash + ")");
    }
    RunState& s = c.state;
    s.t = j.at("t").get<double>();
    s.next_output = j.at("next_output").get<long>();
    s.sample_count = j.at("sample_count").get<long>();
    s.q = VectorOf(j.at("q"));
    s.v = VectorOf(j.at("v"));
    s.lambda = VectorOf(j.at("lambda"));
    s.qdd = VectorOf(j.at("qdd"));
    s.a = VectorOf(j.at("a"));
    s.h_run = j.at("h_run").get<double>();
    s.successes = j.at("successes").get<int>();
    s.stats = ReadStats(j.at("stats"));
    s.start.position_move = j.at("start").at("position_move").get<double>();
    s.start.velocity_change = j.at("start").at("velocity_change").get<double>();
    c.extra = j.value("extra", nlohmann::json::object());
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("not a readable checkpoint (") + e.what() + ")");
  }
  return c;
}

}  // namespace ancf

// Runs of model files (docs/model-format.md), shared by `ancfdae run` and the Python module: read
// the model (with JSON-path overrides), build it, run its analysis, write the outputs it names
// (summary JSON, CSV probes, ParaView series, HDF5 trajectory, checkpoint) into a folder, and keep
// in memory what the caller asks for (the probes' rows, the states, the modes).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/base/types.hpp"
#include "engine/io/model_file.hpp"
#include "engine/modal/modal.hpp"
#include "scenarios/common/cli.hpp"

namespace ancf::cli {

// Bounds given on the command line, overriding the model file's (unset: keep the file's).
struct RunBounds {
  long max_steps = 0;
  double max_seconds = std::numeric_limits<double>::quiet_NaN();
  int max_iterations = 0;
  // Into the analysis: statics (static, and the prestress of modal) or the integrator; the
  // wall-time limit counts from started.
  void Apply(Analysis& a, Clock::time_point started) const;
};

struct ModelRunOptions {
  std::string app = "ancfdae";  // prefix of the lines on stdout and stderr
  std::string label;            // the model in messages ("<label>: bodies[0]...") and the summary's "model"
  std::string out_dir;          // the folder of the model's outputs, created when missing; "" writes no file
  nlohmann::json overrides = nlohmann::json::object();  // {JSON path: value}, applied before reading
  RunBounds bounds;
  CheckpointOptions checkpoint;
  Verbosity verbosity;
  bool print = true;          // the human summary on stdout, warnings on stderr
  bool keep_rows = false;     // every probe row and sample time in ModelRun
  bool keep_state = false;    // q, v, lambda of every sample in ModelRun
  Clock::time_point started;  // start of the wall-time limit
};

// A probe's rows: samples x columns, row by row.
struct ProbeRows {
  std::string name;
  std::vector<std::string> columns;
  std::vector<double> values;
};

// What a run gives back besides its files. Filled as the run goes, so that a run ended by an
// exception keeps what it had computed.
struct ModelRun {
  nlohmann::json summary;  // as written to outputs.summary
  bool ok = false;         // the analysis succeeded and every output was written
  std::vector<double> t;   // keep_rows: the first CSV column of each row (t [s], or the load factor)
  std::vector<ProbeRows> probes;
  std::vector<Eigen::VectorXd> q, v, lambda;  // keep_state: per row (v empty but for dynamics)
  std::vector<Mode> modes;                    // modal: with their shapes
};

// The redundant equations removed, one line on stderr ("<app>: removed 2 redundant ...").
void ReportRedundant(const std::string& app, const BuiltModel& built);
// The --set values PATH=VALUE as {path: value} (json_io::ParseOverride); a path given twice
// keeps its last value.
nlohmann::json ParseOverrides(const std::vector<std::string>& settings, const std::string& option);

// The model file at path as JSON, read and parsed (std::invalid_argument "<path>: ..." when it
// cannot be).
nlohmann::json LoadModelJson(const std::string& path);

// Reads model (the overrides applied), builds it, checks its outputs and runs its analysis into
// run. Bad input (the model, an override, an output path, a checkpoint) throws
// std::invalid_argument before any work, its message prefixed by the label; an analysis that
// fails is run.ok false with its summary; a failure of the machinery (memory, a solver's set-up)
// throws after run.summary holds what was known before the run (cli::Run then writes it).
void RunModelFile(const nlohmann::json& model, const ModelRunOptions& options, ModelRun& run);

// Reads, checks and builds model (the overrides applied), as RunModelFile does before it runs;
// returns the built model.
BuiltModel BuildModelFile(const nlohmann::json& model, const ModelRunOptions& options, ModelFile& file);

}  // namespace ancf::cli

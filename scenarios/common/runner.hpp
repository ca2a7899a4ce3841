// Runs of model files (docs/model-format.md), shared by `ancfdae run` and the Python module: read
// the model (with JSON-path overrides), build it, run its analysis, write the outputs it names
// (summary JSON, CSV probes, ParaView series, HDF5 trajectory, checkpoint) into a folder, and keep
// in memory what the caller asks for (the probes' rows, the states, the modes).
#pragma once

#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/base/types.hpp"
#include "engine/io/hdf5_writer.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/model_kinds.hpp"
#include "engine/io/output_file.hpp"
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

// f(), with a std::invalid_argument it throws prefixed by label (the model's path; "" none).
template <class F>
auto Labelled(const std::string& label, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    if (label.empty()) throw;
    throw std::invalid_argument(label + ": " + e.what());
  }
}

// The redundant equations removed, one line on stderr ("<app>: removed 2 redundant ...").
void ReportRedundant(const std::string& app, const BuiltModel& built);
// The --set values PATH=VALUE as {path: value} (json_io::ParseOverride); a path given twice
// keeps its last value.
nlohmann::json ParseOverrides(const std::vector<std::string>& settings, const std::string& option);

// Where a run's probes and states go: the CSV of the probes (a header with first_column, then
// one row per snapshot; "" none), the HDF5 trajectory ("" none; with_v: with velocities), each
// named by its option in messages; keep_lines >= 0 continues the files of a resumed run after
// that many CSV lines (the header and the samples up to the checkpoint).
struct ProbeFiles {
  std::string csv, csv_option = "outputs.csv";
  std::string hdf5, hdf5_option = "outputs.hdf5";
  std::string first_column = "t";
  bool with_v = true;
  long keep_lines = -1;
};

// The probes of a model file's outputs at each snapshot of a run: written to the files (each
// row whole and flushed), kept in run when asked (the rows, the states), and the last values
// for the summary; columns and values come from the probe kinds (engine/io/model_kinds.hpp).
// A non-finite value or a failed write is an OutputError.
class ProbeOutput {
 public:
  ProbeOutput(const ModelFile& file, const BuiltModel& built, const Assembly& assembly, const ProbeFiles& files,
              ModelRun* run = nullptr, bool keep_rows = false, bool keep_state = false);
  void Write(const ProbeSnapshot& s);
  // Closes the CSV, checking the close.
  void Close() { csv_.Close(); }
  // Writes the summary into the HDF5 file and closes it.
  void Finish(const nlohmann::json& summary);
  // {name: [values]} of the last snapshot written.
  nlohmann::json Last() const;

 private:
  int size() const { return static_cast<int>(file_.outputs.probes.size()); }
  ProbeContext Context(int p) const { return {built_, assembly_, p}; }

  const ModelFile& file_;
  const BuiltModel& built_;
  const Assembly& assembly_;
  ModelRun* run_;
  bool keep_rows_, keep_state_;
  OutputStream csv_;
  Hdf5Trajectory hdf5_;
  std::vector<std::vector<double>> last_;
};

// An HDF5 output path, checked before any work: a regular file (not standard output or a
// device, which HDF5 cannot write), and the probes of file named so that each can be a dataset
// (no '/'); throws std::invalid_argument naming option or the probe. "" passes.
void CheckHdf5Output(const std::string& path, const std::string& option, const ModelFile& file);
// --hdf5 FILE of the dynamic scenarios: the HDF5 trajectory (engine/io/hdf5_writer.hpp) with
// the probes of the scenario's model file (--dump-model).
CLI::Option* AddHdf5Option(CLI::App& app, std::string& path);
// The HDF5 trajectory of a scenario's dynamic run into path (--hdf5), continuing a resumed
// run's file after its keep_lines - 1 samples when keep_lines >= 0; nullptr when path is empty.
std::unique_ptr<ProbeOutput> ScenarioHdf5(const ModelFile& file, const BuiltModel& built, const Assembly& assembly,
                                          const std::string& path, long keep_lines = -1);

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

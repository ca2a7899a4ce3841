// ancfdae: the general runner of model files (docs/model-format.md). `ancfdae run MODEL.json`
// builds the model, runs its analysis (statics by KINSOL, dynamics by IDA or the generalized-alpha
// family, modes about the reference or a static equilibrium) and writes the JSON summary and the
// CSV probes; `ancfdae validate MODEL.json` only reads, checks and builds the model.
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/common/runner.hpp"

namespace {

int RunModel(const std::string& path, const std::string& out_dir, const std::vector<std::string>& settings,
             const ancf::cli::RunBounds& bounds, const ancf::cli::CheckpointOptions& checkpoint,
             const ancf::cli::Verbosity& verbosity) {
  ancf::cli::ModelRunOptions options;
  options.label = path;
  options.out_dir = out_dir;
  options.overrides = ancf::cli::ParseOverrides(settings, "--set");
  options.bounds = bounds;
  options.checkpoint = checkpoint;
  options.verbosity = verbosity;
  options.started = ancf::cli::Started();
  ancf::cli::ModelRun run;
  ancf::cli::RunModelFile(ancf::cli::LoadModelJson(path), options, run);
  return run.ok ? ancf::cli::kExitSuccess : ancf::cli::kExitSolverFailure;
}

// `ancfdae sweep ...`: the sweeps live in the Python package (dask.distributed); this runs
// `python3 -m ancfdae sweep ...` with the package of this build first on PYTHONPATH.
int Sweep(const std::vector<std::string>& args) {
#ifdef ANCFDAE_PYTHON_EXECUTABLE
  const char* old = std::getenv("PYTHONPATH");
  const std::string path = std::string(ANCFDAE_PYTHON_PACKAGE_DIR) + (old && *old ? std::string(":") + old : "");
  setenv("PYTHONPATH", path.c_str(), 1);
  std::vector<std::string> words = {ANCFDAE_PYTHON_EXECUTABLE, "-m", "ancfdae", "sweep"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::cout << std::flush;
  execv(ANCFDAE_PYTHON_EXECUTABLE, argv.data());
  std::cerr << "ancfdae: sweep: cannot start " << ANCFDAE_PYTHON_EXECUTABLE << ": " << std::strerror(errno) << "\n";
  return ancf::cli::kExitSolverFailure;
#else
  (void)args;
  throw std::invalid_argument(
      "sweep: this build has no Python package; configure with -DANCFDAE_PYTHON=ON (pybind11-dev, "
      "python3-distributed)");
#endif
}

int ValidateModel(const std::string& path, const std::vector<std::string>& settings) {
  ancf::cli::ModelRunOptions options;
  options.label = path;
  options.overrides = ancf::cli::ParseOverrides(settings, "--set");
  ancf::ModelFile file;
  const ancf::BuiltModel built = ancf::cli::BuildModelFile(ancf::cli::LoadModelJson(path), options, file);
  ancf::cli::ReportRedundant("ancfdae", built);
  std::cout << path << ": valid (" << built.model.bodies().size() + built.model.rigid_bodies().size() << " bodies, "
            << built.model.num_nodes() << " nodes, " << built.model.constraints().size() << " constraints, "
            << built.redundant.size() << " redundant equations removed)\n";
  return ancf::cli::kExitSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Run or check a model file (format: docs/model-format.md)", "ancfdae"};
  ancf::cli::Configure(app);
  app.require_subcommand(1);
  std::string run_path, validate_path, out_dir = ".";
  CLI::App* run =
      app.add_subcommand("run", "run the model's analysis; write its JSON summary and CSV probes into --out");
  run->add_option("MODEL", run_path, "model file")->required()->type_name("MODEL.json");
  std::vector<std::string> settings;
  const std::string set_help =
      "JSON-path override of the model, PATH=VALUE (materials[0].E=2e8, analysis.integrator=hht); VALUE is JSON "
      "or a word; repeatable; the summary records them";
  run->add_option("--set", settings, set_help)->type_name("PATH=VALUE")->take_all();
  run->add_option("--out", out_dir, "output folder, created when missing (default .)")->type_name("DIR");
  ancf::cli::Verbosity verbosity;
  ancf::cli::AddVerbosity(*run, verbosity);
  ancf::cli::RunBounds bounds;
  ancf::cli::CheckpointOptions checkpoint;
  ancf::cli::AddCheckpointOptions(*run, checkpoint, false);
  ancf::cli::AddMaxSteps(*run, bounds.max_steps,
                         "steps: time steps (dynamic) or load-step attempts (static, prestress)")
      ->description(
          "[-] at most this many time steps (dynamic) or load-step attempts (static, prestress); "
          "overrides the file's max_steps (default the file's)");
  ancf::cli::AddMaxSeconds(*run, bounds.max_seconds)
      ->description("[s] wall-time limit of the analysis; overrides the file's max_seconds (default the file's)");
  ancf::cli::AddMaxIterations(*run, bounds.max_iterations, "")
      ->description(
          "[-] Newton iterations per step or load step; overrides the file's max_iterations (default "
          "the file's)");
  CLI::App* validate = app.add_subcommand("validate", "read, check and build the model without running it");
  // The sweep's options are the Python package's (ancfdae sweep --help shows them).
  CLI::App* sweep = app.add_subcommand("sweep",
                                       "run a model once per case of parameter values, on dask.distributed "
                                       "(ancfdae sweep --help; docs/sweeps.md)");
  sweep->prefix_command()->set_help_flag();
  // The executable's own options (--threads) are taken after the subcommand too.
  run->fallthrough();
  validate->fallthrough();
  validate->add_option("MODEL", validate_path, "model file")->required()->type_name("MODEL.json");
  validate->add_option("--set", settings, set_help)->type_name("PATH=VALUE")->take_all();
  return ancf::cli::Run(app, argc, argv, [&]() {
    if (sweep->parsed()) return Sweep(sweep->remaining());
    return validate->parsed() ? ValidateModel(validate_path, settings)
                              : RunModel(run_path, out_dir, settings, bounds, checkpoint, verbosity);
  });
}

// modal: natural frequencies of a tapered beam under a choice of supports, for one or more
// meshes, and the reproduction of the paper's Table 1 (simply supported tapered beam) after one
// common scale factor. Each run is a model file built from the options (--dump-model writes the
// first), which the engine builds and runs.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/analysis/analysis.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/io/model_file.hpp"
#include "engine/io/vtk_writer.hpp"
#include "scenarios/common/cli.hpp"

namespace {

// The paper's Table 1 (unit unstated) per model and mesh; rows in table order.
struct PaperColumn {
  const char* model;  // "I" or "II"
  int elements;
  std::vector<double> values;
};
const char* const kRowNames[] = {"1st bending", "2nd bending", "torsion", "3rd bending", "4th bending", "longitudinal"};
const PaperColumn kPaper[] = {
    {"I", 1, {0.7425, 32.412, 6.6619, 8.2118}},
    {"II", 1, {0.5556, 32.411, 4.3672, 8.2119}},
    {"I", 10, {0.4796, 2.1654, 2.7872, 4.9098, 8.8814, 8.1149}},
    {"II", 10, {0.4773, 2.1559, 2.7631, 4.8877, 8.8414, 8.1150}},
};

struct MeshRun {
  int elements;
  ancf::ModalResult result;
};

std::vector<double> OursForColumn(const ancf::ModalResult& r, std::size_t rows) {
  const ancf::ModeFamilies f = ancf::GroupModes(r);
  std::vector<double> out;
  auto at = [](const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : std::nan(""); };
  out.push_back(at(f.bending, 0));
  out.push_back(at(f.bending, 1));
  out.push_back(at(f.torsion, 0));
  if (rows == 6) {
    out.push_back(at(f.bending, 2));
    out.push_back(at(f.bending, 3));
  }
  out.push_back(at(f.axial, 0));
  return out;
}

// One run as a model file: the beam along +x with the supports by name (simply: the paper's
// Table 1, pinned with a torsion lock at the start, y and z held at the end) and the modal
// settings.
ancf::ModelFile ModelOf(const ancf::TaperedBeamSpec& beam, int elements, const std::string& supports,
                        const ancf::ModalSettings& settings) {
  ancf::ModelFile f;
  f.title = "modal: tapered beam, " + std::to_string(elements) + " elements, supports " + supports;
  ancf::TaperedBeamSpec spec = beam;
  spec.elements = elements;
  f.materials.push_back({"material", spec.material});
  f.bodies.push_back(ancf::BodyEntry::Beam(spec, "material"));
  auto add = [&f](const std::string& kind, const ancf::NodeRef& node) {
    ancf::JointEntry e;
    e.kind = kind;
    e.node = node;
    f.joints.push_back(e);
    return &f.joints.back();
  };
  const ancf::NodeRef root = ancf::NodeRef::Start(spec.name), tip = ancf::NodeRef::End(spec.name);
  if (supports == "simply") {
    add("spherical", root);
    add("torsion-lock", root);
    add("roller", tip)->fixed = {false, true, true};
  } else if (supports == "clamped-free") {
    add("clamp", root);
  } else if (supports == "clamped-clamped") {
    add("clamp", root);
    add("clamp", tip);
  } else if (supports != "free-free") {
    throw std::invalid_argument("--supports = '" + supports +
                                "': must be one of simply, clamped-free, clamped-clamped, free-free");
  }
  f.analysis.type = ancf::AnalysisType::kModal;
  f.analysis.modal = settings;
  return f;
}

struct Options {
  ancf::TaperedBeamSpec beam;
  std::vector<int> elements{1, 10};
  std::string supports = "simply", solver = "auto", json_path, csv_path, dump_path, vtk_dir;
  ancf::ModalSettings settings;
  bool compare_paper = false;
  double max_seconds = std::numeric_limits<double>::infinity();
  ancf::cli::Verbosity verbosity;
};

void AddOptions(CLI::App& app, Options& o) {
  o.beam.name = "beam";
  ancf::cli::AddTaper(app, o.beam.taper);
  ancf::cli::AddFormulation(app, o.beam.formulation);
  app.add_option("--elements", o.elements, "[-] numbers of elements, one run each (default 1,10)")
      ->delimiter(',')
      ->type_name("N[,N...]");
  ancf::cli::AddNumber(app, "--length", o.beam.length, "m", "beam length");
  ancf::cli::AddSection(app, o.beam.section);
  ancf::cli::AddMaterial(app, o.beam.material, false);
  ancf::cli::AddQuadrature(app, o.beam.quadrature);
  app.add_option("--supports", o.supports, "simply, clamped-free, clamped-clamped or free-free (default simply)")
      ->type_name("NAME");
  app.add_option("--modes", o.settings.modes, "[-] number of lowest modes (default 12)")->type_name("K");
  app.add_option("--solver", o.solver, "eigen solver: auto, dense or sparse (default auto)")->type_name("NAME");
  app.add_option_function<int>(
         "--max-restarts",
         [&o](int n) {
           if (n < 1) throw std::invalid_argument("--max-restarts = " + std::to_string(n) + ": must be >= 1");
           o.settings.max_iterations = n;
         },
         "[-] restarts of the sparse shift-invert Lanczos solver (default " +
             std::to_string(o.settings.max_iterations) + ")")
      ->type_name("N");
  ancf::cli::AddMaxSeconds(app, o.max_seconds)
      ->description(
          "[s] wall-time limit of all runs together, checked before each run and its eigen solve (default none)");
  app.add_flag("--compare-paper", o.compare_paper,
               "compare with the paper's Table 1 (default when the geometry is the paper's)");
  app.add_option("--json", o.json_path, "JSON results file, - for stdout")->type_name("FILE|-");
  app.add_option("--csv", o.csv_path, "CSV file, one row per mode")->type_name("FILE");
  ancf::cli::AddVerbosity(app, o.verbosity);
  app.add_option("--vtk", o.vtk_dir, "ParaView output folder: modal_<N>_mode<k>.vtu per mode (N elements)")
      ->type_name("DIR");
  app.add_option("--dump-model", o.dump_path, "also write the model of the first --elements count as a model file")
      ->type_name("FILE");
}

int Run(Options& o) {
  // The options by name, as the steps below use them.
  const ancf::TaperedBeamSpec& beam = o.beam;
  const std::vector<int>& elements = o.elements;
  const std::string &supports = o.supports, &json_path = o.json_path, &csv_path = o.csv_path;
  const std::string &dump_path = o.dump_path, &vtk_dir = o.vtk_dir;
  ancf::ModalSettings& settings = o.settings;
  const double max_seconds = o.max_seconds;
  bool compare_paper = o.compare_paper;
  if (settings.modes < 1) throw std::invalid_argument("--modes = " + std::to_string(settings.modes) + ": must be >= 1");
  settings.solver = ancf::ParseModalSolver(o.solver, "--solver");
  // Every run's beam and the supports' name before any work.
  ancf::cli::ValidateMeshes(beam, elements);
  ancf::Validate(settings);
  ModelOf(beam, elements.front(), supports, settings);
  // Output paths before any work: a bad one is bad input, not a lost run.
  ancf::cli::CheckOutputs({{"--json", json_path}, {"--csv", csv_path}, {"--dump-model", dump_path}}, vtk_dir);
  // From here on, a failure of the machinery (memory, a solver's set-up) still writes the summary.
  ancf::cli::SetFailureSummary(json_path, "--json", {{"scenario", "modal"}});
  if (!dump_path.empty()) ancf::SaveModelFile(ModelOf(beam, elements.front(), supports, settings), dump_path);
  // The paper's geometry and material: compare by default.
  const ancf::Section& s = beam.section;
  const bool paper_geometry = beam.length == 1.0 && s.a0 == 0.01 && s.b0 == 0.01 && s.a1 == 0.03 && s.b1 == 0.03 &&
                              beam.material.E == 2.1e11 && beam.material.nu == 0.3 && beam.material.rho == 7850.0 &&
                              supports == "simply" && beam.formulation == ancf::Formulation::kContinuum;
  compare_paper = compare_paper || paper_geometry;

  std::vector<MeshRun> runs;
  std::optional<ancf::SolveReport> failure;  // the first failure
  const ancf::Deadline deadline(max_seconds, ancf::cli::Started());
  ancf::cli::Progress progress("modal", o.verbosity);
  for (int n : elements) {
    progress.Update(static_cast<double>(runs.size()) / static_cast<double>(elements.size()),
                    std::to_string(runs.size()) + "/" + std::to_string(elements.size()) + " runs");
    // The wall-time limit and a stop request, before each run (an eigen solve in progress is
    // not interrupted).
    if (auto stop = ancf::cli::RunsStopped(deadline, runs.size(), elements.size())) {
      if (!failure) failure = std::move(stop);
      break;
    }
    ancf::ModelFile file = ModelOf(beam, n, supports, settings);
    // Inside the run too: checked again before its eigen solve.
    file.analysis.statics.max_seconds = max_seconds;
    file.analysis.statics.started = ancf::cli::Started();
    const ancf::BuiltModel built = ancf::BuildModel(file);
    const ancf::Model& model = built.model;
    const ancf::Assembly assembly(model);
    runs.push_back({n, ancf::RunAnalysis(assembly, file.analysis).modes});
    if (!runs.back().result.report.ok() && !failure) {
      failure = runs.back().result.report;
      failure->message = std::to_string(n) + " elements: " + failure->message;
    }
    if (o.verbosity.verbose) std::cerr << "modal: " << n << " elements: " << runs.back().result.report.message << "\n";
    if (!vtk_dir.empty()) ancf::WriteModeShapes(model, runs.back().result, vtk_dir, "modal_" + std::to_string(n));
  }

  // Paper comparison: ANCF I columns for taper I, ANCF II for II and II-consistent; one
  // scale factor over all compared entries (least squares on the logarithms).
  const std::string model_column = beam.taper == ancf::Taper::kI ? "I" : "II";
  struct Row {
    std::string mode;
    int elements;
    double ours, paper;
  };
  std::vector<Row> rows;
  double scale = std::nan("");
  if (compare_paper) {
    for (const MeshRun& run : runs) {
      for (const PaperColumn& col : kPaper) {
        if (col.model != model_column || col.elements != run.elements || !run.result.report.ok()) continue;
        const std::vector<double> ours = OursForColumn(run.result, col.values.size());
        for (std::size_t i = 0; i < col.values.size(); ++i) {
          const int name = col.values.size() == 6 ? static_cast<int>(i) : (i == 3 ? 5 : static_cast<int>(i));
          rows.push_back({kRowNames[name], run.elements, ours[i], col.values[i]});
        }
      }
    }
    double log_sum = 0.0;
    int count = 0;
    for (const Row& r : rows) {
      if (std::isfinite(r.ours)) {
        log_sum += std::log(r.paper / r.ours);
        ++count;
      }
    }
    if (count > 0) scale = std::exp(log_sum / count);
  }

  // Output: table per run, the comparison, JSON, CSV.
  nlohmann::json j;
  j["scenario"] = "modal";
  j["input"] = ancf::cli::BeamInputJson(beam.taper, beam.formulation, beam.length, s, beam.material, false);
  j["input"].update({{"elements", elements},
                     {"supports", supports},
                     {"modes", settings.modes},
                     {"solver", o.solver},
                     {"max_restarts", settings.max_iterations},
                     {"max_seconds", std::isfinite(max_seconds) ? nlohmann::json(max_seconds) : nlohmann::json()}});
  j["runs"] = nlohmann::json::array();
  const bool human = !ancf::cli::StdoutTaken({json_path, csv_path, dump_path});
  bool all_ok = !failure;
  for (const MeshRun& run : runs) {
    nlohmann::json modes = nlohmann::json::array();
    if (human) {
      std::cout << "modal: " << run.elements << " elements, taper " << ancf::ToString(beam.taper) << ", supports "
                << supports << " (" << run.result.report.message << ")\n"
                << "  index  kind          f [Hz]\n";
    }
    all_ok = all_ok && run.result.report.ok();
    for (const ancf::Mode& m : run.result.modes) {
      modes.push_back(ancf::cli::ModeJson(m));
      if (human) {
        std::cout << std::setw(7) << m.index << "  " << std::left << std::setw(10) << ancf::ToString(m.kind)
                  << std::right << std::setw(12) << std::setprecision(6) << m.frequency_hz << "\n";
      }
    }
    nlohmann::json jrun = {{"elements", run.elements},
                           {"taper", std::string(ancf::ToString(beam.taper))},
                           {"status", ancf::cli::StatusWord(run.result.report)},
                           {"flag", run.result.report.flag},
                           {"modes", modes}};
    if (!run.result.report.ok()) jrun["message"] = run.result.report.message;
    j["runs"].push_back(jrun);
  }
  if (compare_paper) {
    // Values that could not be computed (no run with a paper column, a family missing from the
    // modes found) print as "-" and are null in the JSON: never "nan".
    const auto value = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    nlohmann::json jrows = nlohmann::json::array();
    if (human && !std::isfinite(scale)) {
      std::cout << "paper Table 1, ANCF " << model_column
                << " columns: no comparable modes (the paper has 1 and 10 elements)\n";
    } else if (human) {
      std::cout << "paper Table 1, ANCF " << model_column << " columns, one scale factor s = " << std::setprecision(7)
                << scale << " (paper ~ s * f[Hz]):\n"
                << "  mode           elements   ours [Hz]   s * ours     paper   rel. diff\n";
    }
    for (const Row& r : rows) {
      const double diff = scale * r.ours / r.paper - 1.0;
      jrows.push_back({{"mode", r.mode},
                       {"elements", r.elements},
                       {"frequency_hz", value(r.ours)},
                       {"scaled", value(scale * r.ours)},
                       {"paper", r.paper},
                       {"relative_difference", value(diff)}});
      if (human) {
        std::ostringstream ours, scaled, rel;
        ours << std::setprecision(6) << r.ours;
        scaled << std::setprecision(6) << scale * r.ours;
        rel << std::setprecision(2) << diff;
        std::cout << "  " << std::left << std::setw(15) << r.mode << std::right << std::setw(8) << r.elements
                  << std::setw(12) << (std::isfinite(r.ours) ? ours.str() : "-") << std::setw(11)
                  << (std::isfinite(scale * r.ours) ? scaled.str() : "-") << std::setw(10) << r.paper << std::setw(12)
                  << (std::isfinite(diff) ? rel.str() : "-") << "\n";
      }
    }
    j["paper_comparison"] = {{"scale", value(scale)}, {"rows", jrows}};
  }
  ancf::cli::SetOutcome(j, all_ok ? "success" : "failed", failure);
  if (human && !all_ok)
    std::cout << ancf::cli::StatusWord(*failure) << ": " << failure->message << " (" << failure->flag << ")\n";
  if (!json_path.empty()) ancf::cli::WriteJson(j, json_path);
  if (!csv_path.empty()) {
    std::string text =
        "elements,taper,index,kind,frequency_hz,omega_rad_s,axial,bending_y,bending_z,torsion,growth_rate\n";
    for (const MeshRun& run : runs) {
      for (const ancf::Mode& m : run.result.modes) {
        ancf::CsvRow row;
        row << run.elements << ancf::ToString(beam.taper) << m.index << ancf::ToString(m.kind) << m.frequency_hz
            << m.omega_rad_s << m.energy_split.axial << m.energy_split.bending_y << m.energy_split.bending_z
            << m.energy_split.torsion << m.growth_rate;
        text += row.str();
      }
    }
    ancf::WriteOutput(csv_path, text, "--csv");
  }
  return all_ok ? ancf::cli::kExitSuccess : ancf::cli::kExitSolverFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Natural frequencies of a tapered beam; the paper's Table 1", "modal"};
  ancf::cli::Configure(app);
  Options o;
  AddOptions(app, o);
  return ancf::cli::Run(app, argc, argv, [&]() { return Run(o); });
}

// The bad-input catalogue (issue #9): one table of bad inputs across the executables and model
// files, each with the expected exit code and a fragment of the expected message. Every row
// must end within its time limit (no hang), exit with its code (2 bad input, 3 solver failure;
// never a crash), print one line on stderr, and print no NaN or infinity on stdout.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

namespace fs = std::filesystem;

// Every row must finish well within this [s]; bad input is rejected before any solver starts,
// and the few solver-failure rows fail within a fraction of a second.
constexpr int kRowTimeLimit = 60;

// A small valid model file: a clamped 4-element tapered beam under a tip moment, statics.
const char* const kModel = R"({
  "materials": [{"name": "steel", "E": 2.1e11, "nu": 0, "rho": 7850}],
  "bodies": [{"name": "beam", "material": "steel", "length": 1, "elements": 4,
              "section": {"a0": 0.01, "a1": 0.03, "b0": 0.01, "b1": 0.03}}],
  "joints": [{"type": "clamp", "name": "root", "node": "beam:start"}],
  "loads": [{"type": "moment", "node": "beam:end", "moment": [0, 0, 1000]}],
  "analysis": {"type": "static"},
  "outputs": {"probes": [{"type": "position", "name": "tip", "node": "beam:end"}]}
})";

// The analysis of kModel as a dynamic one (generalized-alpha, 0.1 s) and as IDA.
const char* const kStatic = R"("analysis": {"type": "static"})";
const char* const kAlpha = R"("analysis": {"type": "dynamic", "integrator": "hht", "t_end": 0.1, "output_dt": 0.01)";
const char* const kIda = R"("analysis": {"type": "dynamic", "integrator": "ida", "t_end": 0.1, "output_dt": 0.01)";

// kModel with the first occurrence of from replaced by to (from must occur).
std::string Edit(const std::string& from, const std::string& to, std::string text = kModel) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("catalogue: '" + from + "' is not in the model");
  return text.replace(at, from.size(), to);
}

// kModel with its analysis replaced (analysis is the text after "analysis": ... up to, without, the closing brace).
std::string Analysis(const std::string& analysis) { return Edit(kStatic, analysis + "}"); }

// kModel with a second joint.
std::string WithJoint(const std::string& joint) {
  return Edit(R"("node": "beam:start"}])", R"("node": "beam:start"}, )" + joint + "]");
}

// A small valid multibody model (format version 2): a rigid hub driven about z, a beam fixed to it,
// a point mass, a spring-damper, a rotational spring-damper and a torque, dynamics.
const char* const kMultibody = R"({
  "version": 2,
  "materials": [{"name": "steel", "E": 2.1e11, "nu": 0.3, "rho": 7850}],
  "bodies": [
    {"name": "hub", "type": "rigid", "mass": 2, "inertia": [0.02, 0.02, 0.03, 0, 0, 0], "position": [0, 0, 0]},
    {"name": "beam", "material": "steel", "start": [0.1, 0, 0], "length": 1, "elements": 2,
     "section": {"a0": 0.01, "a1": 0.01, "b0": 0.01, "b1": 0.01}, "velocity": [0, 0, 0]}
  ],
  "joints": [
    {"type": "revolute", "name": "motor", "node": "hub", "point": [0, 0, 0], "axis": [0, 0, 1],
     "angle": {"type": "harmonic", "amplitude": 0.1, "frequency": 1}},
    {"type": "fixed", "name": "root", "node": "beam:start", "to": "hub", "point": [0.1, 0, 0]}
  ],
  "loads": [
    {"type": "point-mass", "node": "beam:end", "mass": 0.1},
    {"type": "spring-damper", "node": "beam:end", "to": "ground", "point2": [1.1, 1, 0], "stiffness": 10, "damping": 0.1},
    {"type": "rotational-spring-damper", "joint": "motor", "stiffness": 1, "damping": 0.01},
    {"type": "torque", "node": "hub", "axis": [0, 0, 1], "torque": 0.5}
  ],
  "analysis": {"type": "dynamic", "integrator": "hht", "t_end": 0.01, "output_dt": 0.005, "dt": 1e-3},
  "outputs": {"probes": [{"type": "angle", "name": "a", "joint": "motor"},
                         {"type": "driver", "name": "d", "joint": "motor"},
                         {"type": "reaction", "name": "r", "joint": "root"}]}
})";

// kMultibody with the first occurrence of from replaced by to.
std::string EditMultibody(const std::string& from, const std::string& to) { return Edit(from, to, kMultibody); }

struct Row {
  std::string name;      // the test's name
  std::string exe;       // a scenario's executable or ancfdae
  std::string args;      // {MODEL} is replaced by the model file's path, {OUT} by a scratch folder
  std::string model;     // model-file text, written to {MODEL} when not empty
  int exit_code;         // 2 bad input, 3 solver failure
  std::string fragment;  // part of the stderr line (exit 2) or of stdout or stderr (exit 3)
};

std::vector<Row> Catalogue() {
  const std::string validate = "validate {MODEL}", run = "run {MODEL} --out {OUT}";
  return {
      // ---- Numbers: non-numeric, NaN, infinite, negative and zero lengths and sides ----
      {"BendLoadNan", "bent_cantilever", "--load nan", "", 2, "--load = nan lb: must be finite"},
      {"BendLoadNotANumber", "bent_cantilever", "--load 300,abc", "", 2, "Could not convert: --load = 300,abc"},
      {"BendElementsZero", "bent_cantilever", "--elements 0", "", 2,
       "beam 'bend' elements = 0: must be in [1, 100000]"},
      {"BendDiverges", "bent_cantilever", "--elements 4 --load 1e9 --max-iterations 3", "", 3,
       "failed: 4 elements, P = 1e+09: statics did not converge"},
      {"LengthNonNumeric", "clamped_beam", "--length abc", "", 2, "--length = abc"},
      {"LengthNan", "clamped_beam", "--length nan", "", 2, "--length: nan is not a finite number"},
      {"LengthInfinite", "clamped_beam", "--length inf", "", 2, "--length: inf is not a finite number"},
      {"LengthOverflow", "pendulum", "--length 1e400", "", 2, "--length: 1e400 is not a finite number"},
      {"LengthNegative", "clamped_beam", "--elements 2 --length -1", "", 2, "length = -1 m: must be > 0"},
      {"LengthZero", "pendulum", "--length 0", "", 2, "length = 0 m: must be > 0"},
      {"SideZero", "clamped_beam", "--elements 2 --a0 0", "", 2, "a0 = 0 m: must be > 0"},
      {"SideNegative", "modal", "--b1 -0.01", "", 2, "b1 = -0.01 m: must be > 0"},
      {"SideNan", "element", "--a1 nan", "", 2, "--a1: nan is not a finite number"},
      {"YoungsModulusZero", "clamped_beam", "--elements 2 --E 0", "", 2, "E = 0 Pa: must be > 0"},
      {"DensityNegative", "pendulum", "--rho -1", "", 2, "rho = -1 kg/m3: must be > 0"},
      {"ThreadsNegative", "clamped_beam", "--threads -1", "", 2, "threads = -1: must be >= 0 (0 = automatic)"},
      {"NewtonUpdateUnknown", "pendulum", "--integrator hht --newton lazy", "", 2,
       "--newton = 'lazy': must be one of full, per-step, reuse"},
      {"DampingNegative", "pendulum", "--damping -1", "", 2, "damping = -1 s: must be >= 0"},
      // Dense matrices that cannot fit in this machine's memory (hundreds of GB): refused before
      // any allocation, naming the option that asks for them and the alternative.
      {"DenseJacobianThatCannotFit", "pendulum", "--elements 4000 --linear-solver dense", "", 2,
       "linear_solver = dense: the GGL Jacobian as a dense 96030 x 96030 matrix needs"},
      {"DenseModalProblemThatCannotFit", "modal", "--elements 4000 --solver dense", "", 2,
       "solver = dense: the modal problem as 6 dense 48012 x 48012 matrices needs"},
      // ---- Poisson's ratio ----
      {"PoissonHalf", "clamped_beam", "--elements 2 --nu 0.5", "", 2, "nu = 0.5: must be in [0, 0.5)"},
      {"PoissonAboveHalf", "modal", "--nu 0.7", "", 2, "nu = 0.7: must be in [0, 0.5)"},
      // ---- Element counts and quadrature ----
      {"ElementsZero", "clamped_beam", "--elements 0", "", 2, "elements = 0: must be in [1, 100000]"},
      {"ElementsNegative", "modal", "--elements -3", "", 2, "elements = -3: must be in [1, 100000]"},
      {"ElementsHuge", "pendulum", "--elements 100000000", "", 2, "elements = 100000000: must be in [1, 100000]"},
      {"ElementsNotAnInteger", "pendulum", "--elements 2.5", "", 2, "--elements = 2.5"},
      {"ElementsMalformedList", "clamped_beam", "--elements 2,x", "", 2, "--elements = 2,x"},
      {"QuadratureZero", "clamped_beam", "--elements 2 --quadrature 0,2,2", "", 2, "quadrature nx = 0 points"},
      {"QuadratureTwoCounts", "modal", "--quadrature 2,2", "", 2, "expected 3 comma-separated counts"},
      // ---- Names ----
      {"TaperUnknown", "clamped_beam", "--taper III", "", 2, "taper = 'III': must be one of I, II, II-consistent"},
      {"FormulationUnknown", "pendulum", "--formulation mixed", "", 2, "formulation = 'mixed'"},
      {"IntegratorUnknown", "pendulum", "--integrator rk4", "", 2, "--integrator = 'rk4'"},
      {"SupportsUnknown", "modal", "--supports pinned", "", 2, "--supports = 'pinned'"},
      {"EigenSolverUnknown", "modal", "--solver arpack", "", 2, "--solver = 'arpack'"},
      {"LinearSolverUnknown", "pendulum", "--linear-solver lapack", "", 2, "--linear-solver = 'lapack'"},
      {"UnknownOption", "clamped_beam", "--bogus 1", "", 2, "--bogus"},
      // ---- Vectors ----
      {"VectorTwoComponents", "clamped_beam", "--moment 1,2", "", 2, "--moment: expected 3 comma-separated numbers"},
      {"VectorFourComponents", "clamped_beam", "--force 1,2,3,4", "", 2, "--force"},
      {"VectorNonNumeric", "pendulum", "--gravity a,b,c", "", 2, "--gravity = a,b,c"},
      {"VectorNan", "clamped_beam", "--force 0,nan,0", "", 2, "--force: nan is not a finite number"},
      {"VectorInfinite", "pendulum", "--gravity=0,-inf,0", "", 2, "--gravity: -inf is not a finite number"},
      {"VectorEmptyComponent", "element", "--gravity 1,,2", "", 2,
       "--gravity 1,,2: an empty item in the comma-separated list"},
      {"ElementsEmptyItem", "clamped_beam", "--elements 1,,2", "", 2, "--elements 1,,2: an empty item"},
      {"QuadratureTrailingComma", "modal", "--quadrature=4,2,2,", "", 2, "--quadrature 4,2,2,: an empty item"},
      // ---- Times, steps and tolerances ----
      {"EndTimeZero", "pendulum", "--t-end 0", "", 2, "t_end = 0 s: must be finite and > t0 = 0 s"},
      {"EndTimeNegative", "pendulum", "--t-end -1", "", 2, "t_end = -1 s"},
      {"StepZero", "pendulum", "--integrator hht --dt 0", "", 2, "time step dt = 0 s: must be finite and > 0"},
      {"StepNegative", "pendulum", "--integrator newmark --dt -0.001", "", 2, "time step dt = -0.001 s"},
      {"StepAboveEndTime", "pendulum", "--integrator newmark --t-end 1 --dt 5", "", 2,
       "--dt = 5 s: must not exceed --t-end = 1 s"},
      {"OutputStepZero", "pendulum", "--output-dt 0", "", 2, "output_dt = 0 s: must be > 0"},
      {"OutputStepAboveTheRun", "pendulum", "--t-end 2 --output-dt 5", "", 2,
       "output_dt = 5 s: must be > 0 and <= t_end - t0 = 2 s"},
      // Every value is checked whether or not the chosen integrator uses it.
      {"StepZeroWithIda", "pendulum", "--dt 0", "", 2, "time step dt = 0 s: must be finite and > 0"},
      {"SpectralRadiusWithIda", "pendulum", "--rho-inf 5", "", 2, "rho_inf = 5: must be in [0, 1]"},
      {"HhtAlphaWithIda", "pendulum", "--alpha 5", "", 2, "HHT alpha = 5: must be in [-1/3, 0]"},
      {"AbsoluteToleranceWithTheStepper", "pendulum", "--integrator hht --atol -1", "", 2, "atol = -1: must be > 0"},
      {"MaxOrderWithTheStepper", "pendulum", "--integrator hht --max-order 9", "", 2,
       "max_order = 9: must be in [1, 5]"},
      {"MinStepAboveTheRun", "pendulum", "--integrator hht --min-step 10", "", 2,
       "min_step = 10 s: must be <= t_end - t0 = 2 s"},
      {"RelativeToleranceWithTheStepper", "pendulum", "--integrator hht --rtol 2", "", 2,
       "rtol = 2: must be in (0, 1)"},
      {"NewtonToleranceAboveOne", "slider_crank", "--newton-tol 2", "", 2,
       "Newton tolerance rtol = 2: must be in (0, 1)"},
      {"RelativeToleranceZero", "pendulum", "--rtol 0", "", 2, "rtol = 0: must be in (0, 1)"},
      {"RelativeToleranceNegative", "pendulum", "--rtol -1e-6", "", 2, "rtol = -1e-06: must be in (0, 1)"},
      {"AbsoluteToleranceZero", "pendulum", "--atol 0", "", 2, "atol = 0: must be > 0"},
      {"MaxOrderSix", "pendulum", "--max-order 6", "", 2, "max_order = 6: must be in [1, 5]"},
      {"SpectralRadiusAboveOne", "pendulum", "--integrator generalized-alpha --rho-inf 1.5", "", 2, "rho_inf = 1.5"},
      {"HhtAlphaPositive", "pendulum", "--integrator hht --alpha 0.5", "", 2, "HHT alpha = 0.5: must be in [-1/3, 0]"},
      {"LoadStepsZero", "clamped_beam", "--elements 2 --load-steps 0", "", 2, "load_steps = 0: must be >= 1"},
      {"ModesZero", "modal", "--modes 0", "", 2, "--modes = 0: must be >= 1"},
      {"PerturbIndexOutOfRange", "element", "--perturb 24=0.1", "", 2, "--perturb 24=0.1: expected INDEX=DELTA"},
      // ---- Bounds ----
      {"MaxIterationsZero", "clamped_beam", "--elements 2 --max-iterations 0", "", 2,
       "--max-iterations = 0: must be >= 1"},
      {"MaxStepsZero", "pendulum", "--max-steps 0", "", 2, "--max-steps = 0: must be >= 1"},
      {"MaxSecondsZero", "pendulum", "--max-seconds 0", "", 2, "--max-seconds = 0 s: must be > 0"},
      {"MaxSecondsNegative", "modal", "--max-seconds=-1", "", 2, "--max-seconds = -1 s: must be > 0"},
      {"MaxStepsNonNumeric", "clamped_beam", "--max-steps many", "", 2, "--max-steps = many"},
      {"RunnerMaxSecondsZero", "ancfdae", run + " --max-seconds 0", kModel, 2, "--max-seconds = 0 s: must be > 0"},
      // ---- Overrides by JSON path ----
      {"SetPathWithNoSuchItem", "ancfdae", run + " --set materials[3].E=1", kModel, 2,
       "materials[3]: no such item (materials has 1)"},
      {"SetWithoutValue", "ancfdae", run + " --set materials[0].E", kModel, 2,
       "--set materials[0].E: expected PATH=VALUE, such as materials[0].E=2e8"},
      // ---- Unwritable output paths (found before any solver runs) ----
      {"Hdf5ToStdout", "pendulum", "--hdf5 -", "", 2,
       "--hdf5 -: an HDF5 file must be a regular file, not standard output or a device"},
      {"Hdf5ProbeNameWithASlash", "ancfdae", run,
       Edit(R"("outputs": {"probes": [{"type": "position", "name": "tip")",
            R"("outputs": {"hdf5": "t.h5", "probes": [{"type": "position", "name": "tip/x")"),
       2,
       "outputs.probes[0].name: 'tip/x': not a name for an HDF5 dataset (no '/', not . or ..), needed by outputs.hdf5"},
      {"Hdf5ToADevice", "ancfdae", run, Edit(R"("outputs": {)", R"("outputs": {"hdf5": "/dev/null", )", kModel), 2,
       "outputs.hdf5 /dev/null: an HDF5 file must be a regular file, not standard output or a device"},
      {"JsonPathUnwritable", "clamped_beam", "--elements 2 --json /nonexistent/dir/out.json", "", 2,
       "--json /nonexistent/dir/out.json: the folder /nonexistent/dir does not exist"},
      {"CsvPathUnwritable", "pendulum", "--csv /nonexistent/dir/out.csv", "", 2,
       "--csv /nonexistent/dir/out.csv: the folder /nonexistent/dir does not exist"},
      {"PendulumJsonPathUnwritable", "pendulum", "--json /nonexistent/dir/out.json", "", 2,
       "--json /nonexistent/dir/out.json: the folder /nonexistent/dir does not exist"},
      {"ModalCsvPathUnwritable", "modal", "--csv /nonexistent/dir/modes.csv", "", 2,
       "--csv /nonexistent/dir/modes.csv: the folder /nonexistent/dir does not exist"},
      {"DumpModelPathUnwritable", "clamped_beam", "--elements 2 --dump-model /nonexistent/dir/m.json", "", 2,
       "--dump-model /nonexistent/dir/m.json: the folder /nonexistent/dir does not exist"},
      // ---- Outputs (docs/reliability.md, section 4.2) ----
      {"CsvAndJsonOneFile", "pendulum", "--t-end 0.01 --csv /tmp/ancfdae_same.x --json /tmp/./ancfdae_same.x", "", 2,
       "--csv /tmp/ancfdae_same.x: the same file as --json; give each output its own file"},
      {"DumpAndCsvOneFile", "slider_crank", "--csv /tmp/ancfdae_same.json --dump-model /tmp/ancfdae_same.json", "", 2,
       "--dump-model /tmp/ancfdae_same.json: the same file as --csv"},
      {"JsonAndCsvToStdout", "spin_up", "--json - --csv -", "", 2,
       "--csv -: the same file as --json (standard output)"},
      {"OutputIsAFolder", "clamped_beam", "--elements 2 --json /tmp", "", 2,
       "--json /tmp: is a folder, expected a file"},
      {"VtkFolderUnwritable", "clamped_beam", "--elements 2 --vtk /proc/ancfdae_vtk", "", 2,
       "--vtk /proc/ancfdae_vtk: cannot create the folder"},
      {"ModalVtkFolderUnwritable", "modal", "--elements 2 --vtk /proc/ancfdae_vtk", "", 2,
       "--vtk /proc/ancfdae_vtk: cannot create the folder"},
      {"CsvToAFullDisk", "pendulum", "--t-end 0.01 --csv /dev/full", "", 3,
       "pendulum: output failure: --csv /dev/full: write failed: No space left on device"},
      {"JsonToAFullDisk", "bent_cantilever", "--elements 2 --load 1 --json /dev/full", "", 3,
       "bent_cantilever: output failure: --json /dev/full: write failed: No space left on device"},
      {"ThreadsAboveTheBound", "pendulum", "--threads 100000", "", 2, "threads = 100000: must be <= "},
      {"SummaryAndCsvOneFile", "ancfdae", run,
       Edit(R"("outputs": {)", R"("outputs": {"summary": "same.csv", "csv": "same.csv", )"), 2,
       "same.csv: the same file as outputs.summary"},
      {"ProbesToAFullDisk", "ancfdae", run,
       Edit(R"("outputs": {)", R"("outputs": {"csv": "/dev/full", )", Analysis(kAlpha)), 3,
       "ancfdae: output failure: outputs.csv /dev/full: write failed: No space left on device"},
      {"ProbeNameWithAComma", "ancfdae", validate,
       Edit(R"({"type": "position", "name": "tip", "node": "beam:end"})",
            R"({"type": "position", "name": "tip,x", "node": "beam:end"})"),
       2, "outputs.probes[0].name: 'tip,x': a CSV column name, it must not contain a comma"},
      {"OutputTimesAboveTheLimit", "ancfdae", validate,
       Analysis(R"("analysis": {"type": "dynamic", "integrator": "hht", "t_end": 1e9, "output_dt": 1e-9)"), 2,
       "output_dt = 1e-09 s: gives 1e+18 output times over [0, 1e+09] s, more than the limit 10000000"},
      {"StepBelowTheTimeResolution", "ancfdae", validate,
       Analysis(
           R"("analysis": {"type": "dynamic", "integrator": "hht", "t0": 1e15, "t_end": 1.000000000001e15, "output_dt": 500, "dt": 1e-3)"),
       2, "dt = 0.001 s: below the time resolution at t = 1000000000001000 s (128 s"},
      {"RunnerOutFolderUncreatable", "ancfdae", "run {MODEL} --out /dev/null/out", kModel, 2,
       "--out /dev/null/out: cannot create the folder"},
      {"RunnerSummaryUnwritable", "ancfdae", run,
       Edit(R"("outputs": {)", R"("outputs": {"summary": "/nonexistent/dir/s.json", )"), 2,
       "outputs.summary /nonexistent/dir/s.json: the folder /nonexistent/dir does not exist"},
      // ---- Model files: JSON syntax and types ----
      {"ModelFileMissing", "ancfdae", "validate /nonexistent/model.json", "", 2,
       "/nonexistent/model.json: cannot open the file for reading"},
      {"ModelTruncated", "ancfdae", validate, std::string(kModel).substr(0, 120), 2, "invalid JSON"},
      {"ModelEmpty", "ancfdae", validate, " ", 2, "invalid JSON"},
      {"ModelNotAnObject", "ancfdae", validate, "[1, 2]", 2, "(top level): [1,2] is an array, expected an object"},
      {"ModelNanLiteral", "ancfdae", validate, Edit(R"("length": 1)", R"("length": NaN)"), 2, "invalid JSON"},
      {"ModelNumberOverflow", "ancfdae", run, Edit(R"("length": 1)", R"("length": 1e400)"), 2,
       "invalid JSON: [json.exception.out_of_range.406] number overflow"},
      {"ModelDuplicateKey", "ancfdae", validate, Edit(R"("length": 1)", R"("length": 1, "length": 2)"), 2,
       "invalid JSON: duplicate key 'length'"},
      {"ModelUnknownKey", "ancfdae", validate, Analysis(R"("analysis": {"type": "static", "steps": 4)"), 2,
       "analysis.steps: unknown key (expected one of: type, load_steps"},
      {"ModelWrongTypeString", "ancfdae", validate, Analysis(R"("analysis": {"type": "static", "load_steps": "ten")"),
       2, "analysis.load_steps: \"ten\" is a string, expected an integer"},
      {"ModelWrongTypeFraction", "ancfdae", validate, Edit(R"("elements": 4)", R"("elements": 2.5)"), 2,
       "bodies[0].elements: 2.5 is a number, expected an integer"},
      {"ModelWrongTypeObject", "ancfdae", validate, Edit(R"("length": 1)", R"("length": {"value": 1})"), 2,
       "bodies[0].length"},
      {"ModelVersionUnknown", "ancfdae", validate, Edit("{\n", "{\"version\": 3,\n"), 2, "version: 3, expected 1 or 2"},
      // ---- Model files: values ----
      {"ModelLengthNegative", "ancfdae", validate, Edit(R"("length": 1)", R"("length": -1)"), 2,
       "bodies[0].length: beam 'beam' length = -1 m: must be > 0"},
      {"ModelSideZero", "ancfdae", run, Edit(R"("a0": 0.01)", R"("a0": 0)"), 2,
       "bodies[0].section.a0: beam 'beam' a0 = 0 m: must be > 0"},
      {"ModelPoissonHalf", "ancfdae", validate, Edit(R"("nu": 0)", R"("nu": 0.5)"), 2,
       "materials[0].nu: nu = 0.5: must be in [0, 0.5)"},
      {"ModelElementsZero", "ancfdae", validate, Edit(R"("elements": 4)", R"("elements": 0)"), 2,
       "bodies[0].elements: beam 'beam' elements = 0: must be in [1, 100000]"},
      {"ModelElementsHuge", "ancfdae", validate, Edit(R"("elements": 4)", R"("elements": 1000000)"), 2,
       "bodies[0].elements: beam 'beam' elements = 1000000: must be in [1, 100000]"},
      {"ModelTaperUnknown", "ancfdae", validate, Edit(R"("elements": 4)", R"("elements": 4, "taper": "III")"), 2,
       "bodies[0].taper: 'III', expected one of: I, II, II-consistent"},
      {"ModelMaterialMissing", "ancfdae", validate, Edit(R"("material": "steel")", R"("material": "alu")"), 2,
       "bodies[0].material: 'alu': no material of that name"},
      {"ModelVectorTwoComponents", "ancfdae", validate, Edit("[0, 0, 1000]", "[0, 1000]"), 2,
       "loads[0].moment: [0,1000] is an array, expected an array of 3 numbers [N m]"},
      {"ModelVectorString", "ancfdae", validate, Edit("[0, 0, 1000]", R"([0, "a", 1000])"), 2,
       "loads[0].moment: [0,\"a\",1000] is an array, expected an array of 3 numbers"},
      {"ModelAxisZero", "ancfdae", validate, Edit(R"("length": 1,)", R"("length": 1, "axis": [0, 0, 0],)"), 2,
       "bodies[0].axis: beam 'beam' axis = (0,0,0): must be a nonzero finite direction"},
      {"ModelSectionAxisParallel", "ancfdae", validate, Edit(R"("length": 1,)", R"("length": 1, "y_axis": [1, 0, 0],)"),
       2, "bodies[0].y_axis: beam 'beam' y_axis = (1,0,0) is parallel to axis = (1,0,0): must not be"},
      {"ModelIntegratorUnknown", "ancfdae", validate,
       Analysis(R"("analysis": {"type": "dynamic", "integrator": "rk4", "t_end": 1, "output_dt": 0.01)"), 2,
       "analysis.integrator: 'rk4', expected one of: ida, generalized-alpha, newmark, hht"},
      {"ModelEndTimeZero", "ancfdae", validate,
       Analysis(R"("analysis": {"type": "dynamic", "integrator": "ida", "t_end": 0, "output_dt": 0.01)"), 2,
       "analysis.t_end: t_end = 0 s: must be finite and > t0 = 0 s"},
      {"ModelNewtonUnknown", "ancfdae", validate, Analysis(std::string(kAlpha) + R"(, "newton": "lazy")"), 2,
       "analysis.newton: 'lazy', expected one of: full, per-step, reuse"},
      {"ModelStepNegative", "ancfdae", validate, Analysis(std::string(kAlpha) + R"(, "dt": -0.001)"), 2,
       "time step dt = -0.001 s: must be finite and > 0"},
      {"ModelStepAboveEndTime", "ancfdae", validate, Analysis(std::string(kAlpha) + R"(, "dt": 0.5)"), 2,
       "analysis.dt: dt = 0.5 s: must be <= t_end - t0 = 0.1 s"},
      {"ModelNewmarkBetaHuge", "ancfdae", validate,
       Analysis(
           R"("analysis": {"type": "dynamic", "integrator": "newmark", "t_end": 0.1, "output_dt": 0.01, "beta": 1e300)"),
       2, "analysis.beta: Newmark beta = 1e+300: must be in (0, 1]"},
      {"ModelRelativeToleranceZero", "ancfdae", validate, Analysis(std::string(kIda) + R"(, "rtol": 0)"), 2,
       "rtol = 0: must be in (0, 1)"},
      {"ModelMaxStepsZero", "ancfdae", validate, Analysis(R"("analysis": {"type": "static", "max_steps": 0)"), 2,
       "max_steps = 0: must be >= 1"},
      {"ModelMaxSecondsNegative", "ancfdae", validate, Analysis(std::string(kIda) + R"(, "max_seconds": -1)"), 2,
       "analysis.max_seconds: max_seconds = -1 s: must be > 0"},
      {"ModelMaxIterationsZero", "ancfdae", validate, Analysis(std::string(kIda) + R"(, "max_iterations": 0)"), 2,
       "max_iterations = 0: must be >= 1"},
      // ---- Model files: joints ----
      {"JointOnMissingNode", "ancfdae", validate, Edit("beam:start", "beam:17"), 2,
       "joints[0].node: 'beam:17': node index 17 out of range (body 'beam' has nodes 0..4)"},
      {"JointOnMissingBody", "ancfdae", validate, Edit("beam:start", "tower:start"), 2,
       "joints[0].node: 'tower:start': no body named 'tower'"},
      {"JointNodeMalformed", "ancfdae", validate, Edit("beam:start", "beam:-1"), 2,
       "joints[0].node: 'beam:-1', expected"},
      {"JointKindUnknown", "ancfdae", validate, Edit(R"("type": "clamp")", R"("type": "hinge")"), 2,
       "joints[0].type: 'hinge', expected one of: clamp"},
      {"TwoClampsOnOneNode", "ancfdae", validate,
       WithJoint(R"({"type": "clamp", "name": "again", "node": "beam:start"})"), 2,
       "joints[1] 'again' (clamp at node 0) duplicates joints[0] 'root' (clamp at node 0)"},
      {"OverConstrainedValidate", "ancfdae", validate,
       Edit(R"("type": "static")", R"("type": "static", "redundant": "error")",
            WithJoint(R"({"type": "spherical", "name": "pin", "node": "beam:start"})")),
       2, "joints[1] 'pin' (spherical joint at node 0 to ground point (0,0,0) m) is redundant with or conflicts with"},
      {"OverConstrainedRun", "ancfdae", run,
       Edit(R"("type": "static")", R"("type": "static", "redundant": "error")",
            WithJoint(R"({"type": "spherical", "name": "pin", "node": "beam:start"})")),
       2, "is redundant with or conflicts with the constraints before it"},
      {"OverConstrainedConflicting", "ancfdae", validate,
       WithJoint(R"({"type": "roller", "name": "pin", "node": "beam:start", "fix": ["x"], "point": [1e-3, 0, 0]})"), 2,
       "conflicts with the constraints before it"},
      {"RedundantUnknownChoice", "ancfdae", validate,
       Edit(R"("type": "static")", R"("type": "static", "redundant": "drop")"), 2,
       "analysis.redundant: 'drop', expected one of: remove, error"},
      {"WeldToItself", "ancfdae", validate,
       Edit(R"({"type": "clamp", "name": "root", "node": "beam:start"})",
            R"({"type": "weld", "name": "w", "node": "beam:start", "to": "beam:start"})"),
       2, "weld node_b = 0: must differ from node_a = 0"},
      {"JointNameTwice", "ancfdae", validate, WithJoint(R"({"type": "spherical", "name": "root", "node": "beam:end"})"),
       2, "joints[1].name: 'root' is used twice"},
      {"ReactionOfMissingJoint", "ancfdae", validate,
       Edit(R"({"type": "position", "name": "tip", "node": "beam:end"})", R"({"type": "reaction", "joint": "pin"})"), 2,
       "outputs.probes[0].joint: 'pin': no joint of that name"},
      {"LoadOnGround", "ancfdae", validate, Edit(R"("node": "beam:end", "moment")", R"("node": "ground", "moment")"), 2,
       "loads[0].node: 'ground' is not allowed here"},
      // ---- Curved beams ----
      {"ArcRadiusNegative", "ancfdae", validate,
       Edit(R"("length": 1, )", R"("shape": {"type": "arc", "radius": -1, "angle": 1, "normal": [0, 0, 1]}, )"), 2,
       "bodies[0].shape.radius: beam 'beam' shape.radius = -1 m: must be > 0"},
      {"ArcNormalAlongTheAxis", "ancfdae", validate,
       Edit(R"("length": 1, )", R"("shape": {"type": "arc", "radius": 1, "angle": 1, "normal": [1, 0, 0]}, )"), 2,
       "bodies[0].shape.normal: beam 'beam' shape.normal = (1,0,0) is not perpendicular to axis"},
      {"ArcTighterThanTheSection", "ancfdae", validate,
       Edit(R"("length": 1, )", R"("shape": {"type": "arc", "radius": 0.01, "angle": 1, "normal": [0, 0, 1]}, )"), 2,
       "bodies[0].shape.radius: beam 'beam' shape.radius = 0.01 m: must exceed half the section's larger side"},
      {"ArcLengthInconsistent", "ancfdae", validate,
       Edit(R"("length": 1, )",
            R"("length": 2, "shape": {"type": "arc", "radius": 1, "angle": 1, "normal": [0, 0, 1]}, )"),
       2, "bodies[0].length: 2 m: an arc's length is shape.radius x shape.angle = 1 m (leave it out)"},
      {"ArcCentreInconsistent", "ancfdae", validate,
       Edit(R"("length": 1, )",
            R"("shape": {"type": "arc", "center": [0, 0, 0], "radius": 1, "angle": 1, "normal": [0, 0, 1]}, )"),
       2, "bodies[0].shape.center: (0,0,0) m: must be start + radius (normal x axis) = (0,1,0) m"},
      {"ShapeTypeUnknown", "ancfdae", validate,
       Edit(R"("length": 1, )", R"("length": 1, "shape": {"type": "spiral"}, )"), 2,
       "bodies[0].shape.type: 'spiral', expected one of: line, arc, nodes"},
      {"CurveWithLength", "ancfdae", validate,
       Edit(R"("length": 1, "elements": 4,)",
            R"("length": 1, "shape": {"type": "nodes", "positions": [[0, 0, 0], [1, 0, 0]]},)"),
       2, "bodies[0].length: follows from shape.positions for a curve through points (leave it out)"},
      {"CurvePointsCoincide", "ancfdae", validate,
       Edit(R"("length": 1, "elements": 4,)",
            R"("shape": {"type": "nodes", "positions": [[0, 0, 0], [0.5, 0, 0], [0.5, 0, 0], [1, 0, 0]]}, )"),
       2, "bodies[0].shape.positions[2]: beam 'beam' shape.positions[2] = (0.5,0,0) m: coincides with positions[1]"},
      {"CurveTangentReverses", "ancfdae", validate,
       Edit(
           R"("length": 1, "elements": 4,)",
           R"("shape": {"type": "nodes", "positions": [[0, 0, 0], [1, 0, 0]], "tangents": [[1, 0, 0], [-1, 0.1, 0]]}, )"),
       2, "bodies[0].shape.tangents[1]: beam 'beam' shape.tangents[1]: the curve reverses between nodes 0 and 1"},
      {"CurveElementsMismatch", "ancfdae", validate,
       Edit(R"("length": 1, )", R"("shape": {"type": "nodes", "positions": [[0, 0, 0], [1, 0, 0]]}, )"), 2,
       "bodies[0].elements: beam 'beam' elements = 4: must be one less than the shape's positions (2)"},
      {"CurveTighterThanTheSection", "ancfdae", validate,
       Edit(
           R"("length": 1, "elements": 4,)",
           R"("shape": {"type": "nodes", "positions": [[0, 0, 0], [0.01, 0.01, 0]], "tangents": [[1, 0, 0], [0.2, 1, 0]]}, )"),
       2, "bodies[0].shape: beam 'beam' shape: the curvature radius"},
      {"CurvePointNotAVector", "ancfdae", validate,
       Edit(R"("length": 1, "elements": 4,)", R"("shape": {"type": "nodes", "positions": [[0, 0, 0], [1, 0]]}, )"), 2,
       "bodies[0].shape.positions[1]: [1,0] is an array, expected an array of 3 numbers [m]"},
      {"DistributedRangeOutsideTheBody", "ancfdae", validate,
       Edit(R"({"type": "moment", "node": "beam:end", "moment": [0, 0, 1000]})",
            R"({"type": "distributed-force", "body": "beam", "force": [0, 0, 1], "range": [0.5, 2]})"),
       2, "loads[0].range: distributed force range = [0.5, 2] m: must satisfy 0 <= s0 < s1 <= 1 m"},
      {"DistributedRangeThreeNumbers", "ancfdae", validate,
       Edit(R"({"type": "moment", "node": "beam:end", "moment": [0, 0, 1000]})",
            R"({"type": "distributed-force", "body": "beam", "force": [0, 0, 1], "range": [0, 0.5, 1]})"),
       2, "loads[0].range: an array of 3 numbers, expected 2: [s0, s1] [m] of arc length"},
      {"DistributedOnARigidBody", "ancfdae", validate,
       EditMultibody(R"({"type": "point-mass", "node": "beam:end", "mass": 0.1})",
                     R"({"type": "distributed-force", "body": "hub", "force": [0, 0, 1]})"),
       2, "loads[0].body: 'hub': no beam of that name (beams: beam)"},
      // ---- Multibody model files (format version 2) ----
      {"MultibodyValid", "ancfdae", run, kMultibody, 0, ""},
      {"VisualBoxSideZero", "ancfdae", validate,
       EditMultibody(R"("position": [0, 0, 0]})",
                     R"("position": [0, 0, 0], "visual": {"type": "box", "size": [0.1, 0, 0.1]}})"),
       2, "bodies[0].visual.size: rigid body 'hub' visual.size = (0.1,0,0.1) m: must be three sides > 0"},
      {"VisualShapeUnknown", "ancfdae", validate,
       EditMultibody(R"("position": [0, 0, 0]})", R"("position": [0, 0, 0], "visual": {"type": "sphere"}})"), 2,
       "bodies[0].visual.type: 'sphere', expected one of: box"},
      {"BodyTypeUnknown", "ancfdae", validate, EditMultibody(R"("type": "rigid")", R"("type": "flexible")"), 2,
       "bodies[0].type: 'flexible', expected one of: beam, rigid"},
      {"RigidMassZero", "ancfdae", validate, EditMultibody(R"("mass": 2)", R"("mass": 0)"), 2,
       "bodies[0].mass: rigid body 'hub' mass = 0 kg: must be > 0"},
      {"RigidInertiaFiveNumbers", "ancfdae", validate,
       EditMultibody("[0.02, 0.02, 0.03, 0, 0, 0]", "[0.02, 0.02, 0.03, 0, 0]"), 2,
       "bodies[0].inertia: an array of 5 numbers, expected 6: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] [kg m2]"},
      {"RigidInertiaTriangle", "ancfdae", validate,
       EditMultibody("[0.02, 0.02, 0.03, 0, 0, 0]", "[0.02, 0.02, 0.05, 0, 0, 0]"), 2,
       "bodies[0].inertia: rigid body 'hub' inertia Izz = 0.05 kg m^2: must be < Ixx + Iyy"},
      {"RigidInertiaNotPositive", "ancfdae", validate,
       EditMultibody("[0.02, 0.02, 0.03, 0, 0, 0]", "[0.02, 0.02, 0.03, 0.05, 0, 0]"), 2, "bodies[0].inertia:"},
      {"RigidAxisZero", "ancfdae", validate, EditMultibody(R"("position": [0, 0, 0]})", R"("x_axis": [0, 0, 0]})"), 2,
       "bodies[0].x_axis:"},
      {"BodyVelocityNotAVector", "ancfdae", validate,
       EditMultibody(R"("velocity": [0, 0, 0])", R"("velocity": "fast")"), 2, "bodies[1].velocity:"},
      {"RigidBodyAsBeamNode", "ancfdae", validate,
       EditMultibody(R"("node": "hub", "point")", R"("node": "hub:0", "point")"), 2,
       "joints[0].node: 'hub:0': 'hub' is a rigid body (one node): name it as 'hub'"},
      {"JointToUnknownBody", "ancfdae", validate, EditMultibody(R"("to": "hub")", R"("to": "hubb")"), 2,
       "joints[1].to: 'hubb': no body named 'hubb' (bodies: hub, beam)"},
      {"FixedJointToItself", "ancfdae", validate, EditMultibody(R"("to": "hub")", R"("to": "beam:start")"), 2,
       "joints[1].to:"},
      {"UniversalAxesNotPerpendicular", "ancfdae", validate,
       EditMultibody(R"("type": "fixed", "name": "root")",
                     R"("type": "universal", "axis": [0, 0, 1], "axis2": [0, 1, 1], "name": "root")"),
       2, "joints[1].axis2: universal joint axis2"},
      {"DriveOnACylindricalJoint", "ancfdae", validate,
       EditMultibody(R"("type": "revolute", "name": "motor")", R"("type": "cylindrical", "name": "motor")"), 2,
       "joints[0].angle: unknown key"},
      {"DriveFunctionUnknown", "ancfdae", validate, EditMultibody(R"("type": "harmonic")", R"("type": "sine")"), 2,
       "joints[0].angle.type: 'sine', expected one of: constant, ramp, harmonic, smooth-step, table, expression"},
      {"DistanceLengthNegative", "ancfdae", validate,
       EditMultibody(R"("type": "fixed", "name": "root")", R"("type": "distance", "length": -1, "name": "root")"), 2,
       "joints[1].length: -1 m: must be > 0"},
      {"PointMassNegative", "ancfdae", validate, EditMultibody(R"("mass": 0.1)", R"("mass": -0.1)"), 2,
       "loads[0].mass: -0.1 kg: must be > 0"},
      {"SpringStiffnessNegative", "ancfdae", validate, EditMultibody(R"("stiffness": 10)", R"("stiffness": -10)"), 2,
       "loads[1].stiffness: stiffness = -10 N/m: must be finite and >= 0"},
      {"SpringToGroundWithoutPoint2", "ancfdae", validate, EditMultibody(R"("point2": [1.1, 1, 0], )", ""), 2,
       "loads[1].point2: spring-damper to ground: give point2"},
      {"SpringPointsCoincide", "ancfdae", validate, EditMultibody("[1.1, 1, 0]", "[1.1, 0, 0]"), 2,
       "loads[1].point2: spring-damper point2 = (1.1,0,0) m: must differ from point"},
      {"RotationalSpringUnknownJoint", "ancfdae", validate,
       EditMultibody(R"("joint": "motor", "stiffness")", R"("joint": "motr", "stiffness")"), 2,
       "loads[2].joint: 'motr': no joint of that name"},
      {"RotationalSpringOnAFixedJoint", "ancfdae", validate,
       EditMultibody(R"("joint": "motor", "stiffness")", R"("joint": "root", "stiffness")"), 2,
       "loads[2].joint: 'root' is a fixed joint, expected a revolute joint"},
      {"TorqueAxisZero", "ancfdae", validate,
       EditMultibody(R"("axis": [0, 0, 1], "torque")", R"("axis": [0, 0, 0], "torque")"), 2,
       "loads[3].axis: torque axis = (0,0,0) (dimensionless): must be a nonzero finite vector"},
      {"AssembleNotBoolean", "ancfdae", validate, EditMultibody(R"("dt": 1e-3})", R"("dt": 1e-3, "assemble": 1})"), 2,
       "analysis.assemble:"},
      {"StartViolated", "ancfdae", run,
       EditMultibody(R"({"type": "fixed", "name": "root")",
                     R"({"type": "distance", "node": "beam:end", "point": [1.1, 1, 0], "length": 0.5}, )"
                     R"({"type": "fixed", "name": "root")"),
       2,
       "joints[1] (distance joint of beam:end to ground from (1.1,1,0) m, length 0.5 m) is violated at t0 = 0 s: "
       "equation 0 is off by 0.75 m; fix the geometry, or set analysis.assemble = true"},
      {"AngleProbeOnAFixedJoint", "ancfdae", validate,
       EditMultibody(R"({"type": "angle", "name": "a", "joint": "motor"})",
                     R"({"type": "angle", "name": "a", "joint": "root"})"),
       2, "outputs.probes[0].joint: 'root' is a fixed joint, an angle probe needs a revolute joint"},
      {"DriverProbeWithoutDrive", "ancfdae", validate,
       EditMultibody(R"({"type": "driver", "name": "d", "joint": "motor"})",
                     R"({"type": "driver", "name": "d", "joint": "root"})"),
       2, "outputs.probes[1].joint: 'root' has no drive"},
      // ---- Solver failures from bad models: exit 3 with the reason, nothing lost ----
      {"UnsupportedBeamStatics", "ancfdae", run, Edit(R"({"type": "clamp", "name": "root", "node": "beam:start"})", ""),
       3, "reason: statics did not converge beyond load factor 0"},
      {"MechanismInStatics", "ancfdae", run,
       R"({"version": 2, "bodies": [{"name": "bar", "type": "rigid", "mass": 1, "inertia": [0.01, 0.02, 0.02, 0, 0, 0],
                                     "position": [0.5, 0, 0]}],
           "joints": [{"type": "revolute", "node": "bar", "point": [0, 0, 0], "axis": [0, 0, 1]}],
           "loads": [{"type": "gravity", "g": [0, -9.81, 0]}], "analysis": {"type": "static"}})",
       3, "a mechanism: 1 free motion(s) of bar that nothing resists; support it, or run a dynamic analysis"},
      {"MomentThatInvertsAnElement", "clamped_beam", "--elements 2 --moment 0,0,1e9", "", 3,
       "inverted element, det F <= 0"},
  };
}

// gtest prints a row by its command instead of its bytes.
void PrintTo(const Row& row, std::ostream* os) { *os << row.exe << " " << row.args; }

class BadInputCatalogue : public ::testing::TestWithParam<Row> {};

// NaN or infinity as a printed number ("nan", "-nan", "inf", "-inf", "infinity"), not inside a word.
bool HasNonFiniteToken(const std::string& text) {
  static const std::regex token(R"((^|[^A-Za-z_])[-+]?(nan|inf|infinity)([^A-Za-z_]|$))", std::regex::icase);
  return std::regex_search(text, token);
}

TEST_P(BadInputCatalogue, ExitsWithItsCodeAndMessage) {
  const Row& row = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("ancfdae_catalogue_" + row.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string args = row.args;
  const auto substitute = [&args](const std::string& key, const std::string& value) {
    for (std::size_t at = args.find(key); at != std::string::npos; at = args.find(key, at + value.size())) {
      args.replace(at, key.size(), value);
    }
  };
  if (!row.model.empty()) {
    std::ofstream(dir / "model.json") << row.model;
    substitute("{MODEL}", (dir / "model.json").string());
  }
  substitute("{OUT}", (dir / "out").string());

  const test::CommandResult r = test::RunExecutable(row.exe, args, kRowTimeLimit);
  ASSERT_NE(r.exit_code, 124) << row.exe << " " << args << ": did not finish within " << kRowTimeLimit << " s";
  EXPECT_EQ(r.exit_code, row.exit_code) << row.exe << " " << args << "\nstdout: " << r.out << "\nstderr: " << r.err;
  if (row.exit_code == 2) {
    // Bad input: one line on stderr naming the problem, nothing on stdout.
    EXPECT_NE(r.err.find(row.fragment), std::string::npos) << row.exe << " " << args << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind(row.exe + ": error: ", 0), 0u) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  } else {
    // Solver failure: the reason in the summary on stdout; output failure: on stderr.
    EXPECT_NE((r.out + r.err).find(row.fragment), std::string::npos)
        << row.exe << " " << args << " -> " << r.out << r.err;
  }
  EXPECT_FALSE(HasNonFiniteToken(r.out)) << r.out;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Rows, BadInputCatalogue, ::testing::ValuesIn(Catalogue()),
                         [](const ::testing::TestParamInfo<Row>& info) { return info.param.name; });

TEST(BadInputCatalogueSize, HasAtLeastFortyRows) { EXPECT_GE(Catalogue().size(), 40u); }

TEST(BadInputCatalogueTokens, RecognisesNonFiniteNumbersOnly) {
  EXPECT_TRUE(HasNonFiniteToken("tip: nan 0 0"));
  EXPECT_TRUE(HasNonFiniteToken("error -inf"));
  EXPECT_TRUE(HasNonFiniteToken("x,-nan,1"));
  EXPECT_FALSE(HasNonFiniteToken("information about finite infinitely many"));
}

}  // namespace
}  // namespace ancf

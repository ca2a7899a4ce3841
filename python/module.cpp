// The compiled part of the Python package ancfdae (python/ancfdae/__init__.py is its face): reads
// and checks model JSON, applies JSON-path overrides, and runs a model through the same runner
// as `ancfdae run` (scenarios/common/runner.hpp), returning plain data (text, numpy arrays) so
// that results pickle. The engine works in a thread of its own without the GIL; no Python code
// runs inside it, and Ctrl-C stops it at its next step.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <exception>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "engine/assembly/threads.hpp"
#include "engine/base/stop.hpp"
#include "engine/base/version.hpp"
#include "engine/element/kernel.hpp"
#include "engine/io/hdf5_writer.hpp"
#include "engine/io/json_reader.hpp"
#include "engine/io/model_file.hpp"
#include "scenarios/common/cli.hpp"
#include "scenarios/common/runner.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace {

// rows (each of the same size n) as a samples x n array.
py::array_t<double> Stack(const std::vector<Eigen::VectorXd>& rows) {
  const py::ssize_t n = rows.empty() ? 0 : rows.front().size();
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), n});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (py::ssize_t k = 0; k < n; ++k) m(static_cast<py::ssize_t>(i), k) = rows[i](k);
  }
  return a;
}

py::array_t<double> Vector(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// The model text read and checked as a model file, its messages prefixed by label; returns
// the text as parsed (duplicate keys and deep nesting rejected, as the executables do).
std::string Check(const std::string& text, const std::string& label) {
  return ancf::cli::Labelled(label, [&] {
    const json j = ancf::json_io::ParseText(text);
    ancf::ReadModelFile(j);
    return j.dump();
  });
}

// text with the overrides {path: value} applied (then checked as a model file).
std::string Override(const std::string& text, const std::string& overrides, const std::string& label) {
  json j = ancf::json_io::ParseText(text);
  const json o = ancf::json_io::ParseText(overrides);
  ancf::cli::Labelled(label, [&] {
    for (auto it = o.begin(); it != o.end(); ++it) ancf::json_io::ApplyOverride(j, it.key(), it.value());
  });
  return Check(j.dump(), label);
}

// Runs the model; bad input raises BadInput (before any work), anything else comes back as a
// result with status "failed" and what was computed before it.
py::dict Run(const std::string& text, const std::string& label, const std::string& out_dir, bool keep_state,
             int threads, bool progress, double max_seconds) {
  ancf::cli::ModelRunOptions options;
  options.app = "ancfdae";
  options.label = label;
  options.out_dir = out_dir;
  options.print = false;
  options.keep_rows = true;
  options.keep_state = keep_state;
  options.verbosity.quiet = !progress;
  options.verbosity.log_progress = progress && isatty(STDERR_FILENO) == 0;
  options.bounds.max_seconds = max_seconds;
  const json model = ancf::json_io::ParseText(text);
  ancf::cli::ModelRun run;
  // Runs in one process take turns: the stop request, the element threads and the pending
  // failure summary are the process's. The lock is taken without the GIL, so that a run
  // waiting for it never blocks the one holding it.
  static std::mutex running;
  std::unique_lock<std::mutex> turn(running, std::defer_lock);
  {
    py::gil_scoped_release release;
    turn.lock();
  }
  ancf::ClearStopRequest();
  options.started = ancf::Clock::now();
  ancf::SetElementThreads(threads);
  // The engine runs in a thread of its own, without the GIL; this one checks for Ctrl-C (a
  // Python signal handler only runs in Python code) and turns it into a stop request: the
  // run ends at its next step and comes back with status "interrupted".
  std::exception_ptr error;
  std::promise<void> finished;
  std::future<void> done = finished.get_future();
  std::thread engine([&] {
    try {
      ancf::cli::RunModelFile(model, options, run);
    } catch (...) {
      error = std::current_exception();
    }
    finished.set_value();
  });
  for (;;) {
    std::future_status status;
    {
      py::gil_scoped_release release;
      status = done.wait_for(std::chrono::milliseconds(50));
    }
    if (status == std::future_status::ready) break;
    if (PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      ancf::RequestStop(SIGINT);
    }
  }
  engine.join();
  if (error) {
    try {
      std::rethrow_exception(error);
    } catch (const std::invalid_argument&) {
      throw;
    } catch (const std::exception& e) {
      // The machinery failed (memory, a solver's set-up): the summary of what was known.
      const ancf::cli::Failure failure = ancf::cli::FailureOf(e);
      ancf::cli::WriteFailureSummary("ancfdae", failure.reason, failure.flag);
      run.ok = false;
      run.summary["status"] = "failed";
      run.summary["reason"] = failure.reason;
      run.summary["flag"] = failure.flag;
    }
  }
  py::dict out;
  out["summary"] = run.summary.dump(-1, ' ', false, json::error_handler_t::replace);
  out["t"] = Vector(run.t);
  py::list probes;
  for (const ancf::cli::ProbeRows& p : run.probes) {
    const py::ssize_t columns = static_cast<py::ssize_t>(p.columns.size());
    py::array_t<double> values({static_cast<py::ssize_t>(run.t.size()), columns});
    std::copy(p.values.begin(), p.values.end(), values.mutable_data());
    probes.append(py::make_tuple(p.name, p.columns, values));
  }
  out["probes"] = probes;
  if (keep_state) {
    out["q"] = Stack(run.q);
    const bool has_v = !run.v.empty() && run.v.front().size() > 0;
    out["v"] = has_v ? py::object(Stack(run.v)) : py::none();
    out["lam"] = Stack(run.lambda);
  }
  py::list modes;
  for (const ancf::Mode& m : run.modes) {
    py::array_t<double> shape(m.shape.size());
    std::copy(m.shape.data(), m.shape.data() + m.shape.size(), shape.mutable_data());
    modes.append(py::make_tuple(m.index, m.frequency_hz, std::string(ancf::ToString(m.kind)), shape));
  }
  out["modes"] = modes;
  return out;
}

}  // namespace

PYBIND11_MODULE(_ancfdae, m) {
  m.doc() = "The compiled engine of the ancfdae package (use the package, not this module).";
  static py::exception<std::invalid_argument> bad_input(m, "BadInput", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      bad_input(e.what());
    }
  });
  m.attr("__version__") = ANCFDAE_VERSION_STRING;
  m.attr("HDF5_FORMAT") = ancf::kHdf5Format;
  m.def("kernel", &ancf::kernel::KernelDescription,
        "The element kernel's instruction set in this process, and those of the build; raises BadInput for a bad "
        "ANCFDAE_ISA.");
  m.def("check", &Check, py::arg("text"), py::arg("label"),
        "The model JSON text read and checked as a model file; raises BadInput naming the JSON path.");
  m.def("override", &Override, py::arg("text"), py::arg("overrides"), py::arg("label"),
        "The model JSON text with the overrides (JSON text {path: value}) applied, checked.");
  m.def("run", &Run, py::arg("text"), py::arg("label"), py::arg("out_dir"), py::arg("keep_state"), py::arg("threads"),
        py::arg("progress"), py::arg("max_seconds"),
        "Runs a model; returns its summary (JSON text), the sample times, the probes' rows, the states and the "
        "modes.");
}

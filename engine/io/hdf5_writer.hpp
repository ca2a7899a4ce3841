// HDF5 trajectories (docs/model-format.md, outputs.hdf5; --hdf5 of the dynamic scenarios): one
// file per run with the datasets t [s] (statics and modal: the load factor), q, v, lambda
// (samples x coordinates; v only for dynamics) and probes/<name> (samples x columns, with the
// column names in the attribute "columns"; the group's attribute "order" lists the probes in
// the model's order), and the string attributes "model" (the model file's JSON), "format" and,
// when the run has ended, "summary" (its summary JSON). Serial libhdf5 (1.10).
//
// While the run goes, the datasets are chunked (about 4 KB a chunk), extended by one row per
// sample and the file is flushed after each sample, uncompressed: a compressed chunk that grows
// moves in the file, and a kill between two flushes could then leave the last flushed index
// pointing at space reused since. So a run that is killed leaves a readable file with every
// sample flushed before. When the run ends (success, failure or interruption: Close), the file is
// rewritten compressed (shuffle + deflate, chunks of about 64 KB) through a temporary renamed
// over it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ancf {

// The identification written to the attribute "format".
inline constexpr const char* kHdf5Format = "ancfdae trajectory 1";

struct Hdf5Probe {
  std::string name;
  std::vector<std::string> columns;
};

class Hdf5Trajectory {
 public:
  Hdf5Trajectory() = default;
  // Creates path (replacing a file there) with the empty datasets: q and lambda of n_q and
  // n_lambda columns, v when with_v. option names the file in messages; a failure is an
  // OutputError "<option> <path>: ...".
  Hdf5Trajectory(const std::string& path, const std::string& option, const std::string& model_json, int n_q,
                 int n_lambda, bool with_v, const std::vector<Hdf5Probe>& probes);
  // Opens the file of a run to continue and keeps its first keep rows (the samples up to a
  // checkpoint); throws std::invalid_argument when it is not such a file or has fewer rows.
  static Hdf5Trajectory Continue(const std::string& path, const std::string& option, long keep,
                                 const std::vector<Hdf5Probe>& probes);
  Hdf5Trajectory(Hdf5Trajectory&& other) noexcept;
  Hdf5Trajectory& operator=(Hdf5Trajectory&& other) noexcept;
  Hdf5Trajectory(const Hdf5Trajectory&) = delete;
  Hdf5Trajectory& operator=(const Hdf5Trajectory&) = delete;
  // Closes the file without a summary (a run ended by an exception).
  ~Hdf5Trajectory();

  bool is_open() const { return file_ >= 0; }
  // One sample (v ignored without the v dataset; probes in the order given at creation), then a
  // flush; an OutputError when a write fails.
  void Write(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
             const std::vector<std::vector<double>>& probes);
  // Writes the summary attribute and closes the file; an OutputError when that fails.
  void Close(const std::string& summary_json);

 private:
  void Release() noexcept;
  [[noreturn]] void Fail(const std::string& what) const;
  void Append(std::size_t dataset, const double* row);

  std::int64_t file_ = -1;              // hid_t
  std::vector<std::int64_t> datasets_;  // t, q, lambda, [v], probes...
  std::vector<long> columns_;           // of each dataset, 0 for the one-dimensional t
  bool with_v_ = false;
  long rows_ = 0;
  std::string path_, option_;
};

}  // namespace ancf

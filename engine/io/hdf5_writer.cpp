// HDF5 trajectories (see hdf5_writer.hpp), through the C API of serial libhdf5.
#include "engine/io/hdf5_writer.hpp"

#include <hdf5.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "engine/io/output_file.hpp"

namespace ancf {
namespace {

static_assert(std::is_same_v<hid_t, std::int64_t>, "hid_t is stored as std::int64_t");

// Chunks of about 64 KB in the compressed file (large enough to compress well), and of about
// 4 KB while streaming: the flush after each sample writes each dataset's last chunk whole.
constexpr hsize_t kCompressedChunkBytes = 65536;
constexpr hsize_t kStreamingChunkBytes = 4096;

// An HDF5 identifier closed by its own close function on scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  // The identifier, no longer closed here.
  hid_t release() { return std::exchange(id_, -1); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// A variable-length UTF-8 string type (h5py reads it as str).
hid_t StringType() {
  const hid_t type = H5Tcopy(H5T_C_S1);
  if (type >= 0 && (H5Tset_size(type, H5T_VARIABLE) < 0 || H5Tset_cset(type, H5T_CSET_UTF8) < 0)) {
    H5Tclose(type);
    return -1;
  }
  return type;
}

// A scalar string attribute name = text on object, replacing one there; false on failure.
bool WriteStringAttribute(hid_t object, const char* name, const std::string& text) {
  if (H5Aexists(object, name) > 0 && H5Adelete(object, name) < 0) return false;
  Handle type(StringType(), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!type.ok() || !space.ok()) return false;
  Handle attribute(H5Acreate2(object, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* data = text.c_str();
  return attribute.ok() && H5Awrite(attribute.get(), type.get(), &data) >= 0;
}

// The string attribute name of object, or "" when there is none.
std::string ReadStringAttribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return "";
  Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  Handle type(StringType(), H5Tclose);
  Handle stored(attribute.ok() ? H5Aget_type(attribute.get()) : -1, H5Tclose);
  if (!type.ok() || !stored.ok() || H5Tget_class(stored.get()) != H5T_STRING || H5Tis_variable_str(stored.get()) <= 0) {
    return "";
  }
  char* data = nullptr;
  if (H5Aread(attribute.get(), type.get(), &data) < 0 || data == nullptr) return "";
  std::string text(data);
  H5free_memory(data);
  return text;
}

// An empty extendible dataset of rows x columns doubles (rank 1: rows only), chunked, and
// compressed when compress.
hid_t CreateDataset(hid_t where, const std::string& name, long columns, int rank, bool compress) {
  const hsize_t width = static_cast<hsize_t>(std::max(1L, columns));
  const hsize_t dims[2] = {0, static_cast<hsize_t>(columns)};
  // A dataset of no columns (no constraints) has an unlimited width, so that it can be chunked.
  const hsize_t max[2] = {H5S_UNLIMITED, columns == 0 ? H5S_UNLIMITED : static_cast<hsize_t>(columns)};
  const hsize_t bytes = compress ? kCompressedChunkBytes : kStreamingChunkBytes;
  const hsize_t chunk[2] = {std::max<hsize_t>(1, bytes / (8 * width)), width};
  Handle space(H5Screate_simple(rank, dims, max), H5Sclose);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!space.ok() || !plist.ok() || H5Pset_chunk(plist.get(), rank, chunk) < 0) return -1;
  if (compress && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0 &&
      (H5Pset_shuffle(plist.get()) < 0 || H5Pset_deflate(plist.get(), 4) < 0)) {
    return -1;
  }
  return H5Dcreate2(where, name.c_str(), H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT);
}

std::string Joined(const std::vector<std::string>& columns) {
  std::string text;
  for (const std::string& c : columns) text += (text.empty() ? "" : ",") + c;
  return text;
}

std::vector<std::string> Split(const std::string& text) {
  std::vector<std::string> items;
  std::size_t from = 0;
  while (from < text.size()) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    items.push_back(text.substr(from, comma - from));
    from = comma + 1;
  }
  return items;
}

// Rows of a dataset (its first dimension), -1 on failure.
long Rows(hid_t dataset) {
  Handle space(H5Dget_space(dataset), H5Sclose);
  hsize_t dims[2] = {0, 0};
  if (!space.ok() || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0) return -1;
  return static_cast<long>(dims[0]);
}

// Sets the rows of a dataset of columns columns.
bool SetRows(hid_t dataset, long rows, long columns) {
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
  return H5Dset_extent(dataset, dims) >= 0;
}

// Writes (or reads, when read) count rows from row start of a dataset of columns columns and
// the given rank, to or from data.
bool Rows(hid_t dataset, int rank, long columns, long start, long count, double* data, bool read) {
  if (count == 0 || columns == 0) return true;
  const hsize_t first[2] = {static_cast<hsize_t>(start), 0};
  const hsize_t size[2] = {static_cast<hsize_t>(count), static_cast<hsize_t>(columns)};
  Handle file_space(H5Dget_space(dataset), H5Sclose);
  Handle memory_space(H5Screate_simple(rank, size, nullptr), H5Sclose);
  if (!file_space.ok() || !memory_space.ok() ||
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, first, nullptr, size, nullptr) < 0) {
    return false;
  }
  return (read ? H5Dread(dataset, H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT, data)
               : H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT, data)) >= 0;
}

// A new file at path: the 1.8 file format, which stores large attributes (a long model) densely
// and which HDF5 1.8 reads.
// File access for streaming: the 1.8 format, and a metadata cache that never evicts, so that
// the metadata on disk (extents, chunk indices) changes only at a flush: a kill between two
// flushes leaves the datasets as the last flush wrote them, all of one length (rows written
// since, and chunks evicted since, lie beyond what that metadata points at). -1 on failure.
hid_t StreamingAccess() {
  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5AC_cache_config_t config;
  config.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  if (access < 0 || H5Pset_libver_bounds(access, H5F_LIBVER_V18, H5F_LIBVER_V18) < 0 ||
      H5Pget_mdc_config(access, &config) < 0) {
    if (access >= 0) H5Pclose(access);
    return -1;
  }
  config.incr_mode = H5C_incr__off;
  config.flash_incr_mode = H5C_flash_incr__off;
  config.decr_mode = H5C_decr__off;
  config.evictions_enabled = false;
  if (H5Pset_mdc_config(access, &config) < 0) {
    H5Pclose(access);
    return -1;
  }
  return access;
}

hid_t CreateFile(const std::string& path) {
  Handle access(StreamingAccess(), H5Pclose);
  if (!access.ok()) return -1;
  return H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get());
}

// The datasets of a trajectory file: their paths, columns (1 for t) and rank.
struct Layout {
  std::vector<std::string> names;
  std::vector<long> columns;
  std::vector<Hdf5Probe> probes;
  int Rank(std::size_t d) const { return d == 0 ? 1 : 2; }
};

Layout MakeLayout(int n_q, int n_lambda, bool with_v, const std::vector<Hdf5Probe>& probes) {
  Layout l{{"t", "q", "lambda"}, {1, n_q, n_lambda}, probes};
  if (with_v) {
    l.names.push_back("v");
    l.columns.push_back(n_q);
  }
  for (const Hdf5Probe& p : probes) {
    l.names.push_back("probes/" + p.name);
    l.columns.push_back(static_cast<long>(p.columns.size()));
  }
  return l;
}

// Creates the layout's empty datasets in file (and the probes' group with its attributes) into
// datasets; false on failure (what names it).
bool CreateLayout(hid_t file, const Layout& l, bool compress, std::vector<hid_t>& datasets, std::string& what) {
  Handle group(H5Gcreate2(file, "probes", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  std::vector<std::string> order;
  for (const Hdf5Probe& p : l.probes) order.push_back(p.name);
  if (!group.ok() || !WriteStringAttribute(group.get(), "order", Joined(order))) {
    what = "cannot create the group probes";
    return false;
  }
  for (std::size_t d = 0; d < l.names.size(); ++d) {
    datasets.push_back(CreateDataset(file, l.names[d], l.columns[d], l.Rank(d), compress));
    if (datasets.back() < 0) {
      what = "cannot create the dataset " + l.names[d];
      return false;
    }
  }
  for (std::size_t p = 0; p < l.probes.size(); ++p) {
    if (!WriteStringAttribute(datasets[l.names.size() - l.probes.size() + p], "columns", Joined(l.probes[p].columns))) {
      what = "cannot write the columns of probes/" + l.probes[p].name;
      return false;
    }
  }
  return true;
}

// The layout of an open trajectory file, "" or why it is not one.
std::string ReadLayout(hid_t file, Layout& l) {
  if (ReadStringAttribute(file, "format") != kHdf5Format) return "not an ancfdae trajectory";
  if (H5Lexists(file, "probes", H5P_DEFAULT) <= 0) return "it has no group probes";
  for (const char* name : {"t", "q", "lambda"}) {
    if (H5Lexists(file, name, H5P_DEFAULT) <= 0) return std::string("it has no dataset ") + name;
  }
  Handle group(H5Gopen2(file, "probes", H5P_DEFAULT), H5Gclose);
  l.names = {"t", "q", "lambda"};
  if (H5Lexists(file, "v", H5P_DEFAULT) > 0) l.names.push_back("v");
  for (const std::string& name : Split(ReadStringAttribute(group.get(), "order"))) {
    if (H5Lexists(group.get(), name.c_str(), H5P_DEFAULT) <= 0) return "it has no dataset probes/" + name;
    Handle d(H5Dopen2(group.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
    l.probes.push_back({name, Split(ReadStringAttribute(d.get(), "columns"))});
    l.names.push_back("probes/" + name);
  }
  for (std::size_t d = 0; d < l.names.size(); ++d) {
    Handle dataset(H5Dopen2(file, l.names[d].c_str(), H5P_DEFAULT), H5Dclose);
    Handle space(dataset.ok() ? H5Dget_space(dataset.get()) : -1, H5Sclose);
    hsize_t dims[2] = {0, 0};
    if (!space.ok() || H5Sget_simple_extent_ndims(space.get()) != l.Rank(d) ||
        H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0) {
      return "its dataset " + l.names[d] + " cannot be read";
    }
    l.columns.push_back(l.Rank(d) == 1 ? 1 : static_cast<long>(dims[1]));
  }
  return "";
}

// Copies the trajectory file from into a new file to: the first rows rows of every dataset
// (all when rows < 0), compressed or not, and the attributes (the summary when with_summary).
// "" or what failed.
std::string CopyTrajectory(const std::string& from, const std::string& to, long rows, bool compress,
                           bool with_summary) {
  Handle source(H5Fopen(from.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!source.ok()) return "cannot open it";
  Layout l;
  const std::string problem = ReadLayout(source.get(), l);
  if (!problem.empty()) return problem;
  const hid_t target_id = CreateFile(to);
  if (target_id < 0) return "cannot create " + to;
  Handle target(target_id, H5Fclose);
  for (const char* name : {"format", "model", "summary"}) {
    if (name == std::string("summary") && !with_summary) continue;
    if (H5Aexists(source.get(), name) > 0 &&
        !WriteStringAttribute(target.get(), name, ReadStringAttribute(source.get(), name))) {
      return std::string("cannot copy the attribute ") + name;
    }
  }
  std::vector<hid_t> datasets;
  std::string what;
  const bool created = CreateLayout(target.get(), l, compress, datasets, what);
  std::string failure = created ? "" : what;
  for (std::size_t d = 0; created && failure.empty() && d < l.names.size(); ++d) {
    Handle in(H5Dopen2(source.get(), l.names[d].c_str(), H5P_DEFAULT), H5Dclose);
    const long available = in.ok() ? Rows(in.get()) : -1;
    const long n = rows < 0 ? available : rows;
    if (available < n || !SetRows(datasets[d], n, l.columns[d])) {
      failure = "cannot copy " + l.names[d];
      break;
    }
    // In blocks of about 1 MB.
    const long block = std::max(1L, 131072L / std::max(1L, l.columns[d]));
    std::vector<double> buffer(static_cast<std::size_t>(std::min(block, std::max(1L, n)) * l.columns[d]));
    for (long start = 0; start < n && failure.empty(); start += block) {
      const long count = std::min(block, n - start);
      if (!Rows(in.get(), l.Rank(d), l.columns[d], start, count, buffer.data(), true) ||
          !Rows(datasets[d], l.Rank(d), l.columns[d], start, count, buffer.data(), false)) {
        failure = "cannot copy " + l.names[d];
      }
    }
  }
  for (hid_t d : datasets) {
    if (d >= 0 && H5Dclose(d) < 0 && failure.empty()) failure = "cannot close a dataset";
  }
  // The close writes the last metadata: checked before the copy replaces anything.
  if (H5Fclose(target.release()) < 0 && failure.empty()) failure = "cannot close " + to;
  return failure;
}

// Replaces path (the target of a symlink) by a copy of it (CopyTrajectory) through a temporary
// of a unique name beside it, renamed over it.
std::string Rewrite(const std::string& path, long rows, bool compress, bool with_summary) {
  std::error_code ec;
  const std::filesystem::path target =
      std::filesystem::is_symlink(path, ec) ? std::filesystem::canonical(path, ec) : std::filesystem::path(path);
  if (ec) return "cannot follow the link " + path;
  const std::string temporary = target.string() + "." + std::to_string(getpid()) + ".rewrite.tmp";
  std::string failure = CopyTrajectory(path, temporary, rows, compress, with_summary);
  if (failure.empty() && std::rename(temporary.c_str(), target.c_str()) != 0) failure = "cannot rename " + temporary;
  if (!failure.empty()) std::remove(temporary.c_str());
  return failure;
}

}  // namespace

Hdf5Trajectory::Hdf5Trajectory(const std::string& path, const std::string& option, const std::string& model_json,
                               int n_q, int n_lambda, bool with_v, const std::vector<Hdf5Probe>& probes)
    : with_v_(with_v), path_(path), option_(option) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // failures are reported by the messages below
  try {
    file_ = CreateFile(path);
    if (file_ < 0) Fail("cannot create the file");
    if (!WriteStringAttribute(file_, "format", kHdf5Format) || !WriteStringAttribute(file_, "model", model_json)) {
      Fail("cannot write the model attribute");
    }
    const Layout l = MakeLayout(n_q, n_lambda, with_v, probes);
    columns_ = l.columns;
    std::string what;
    if (!CreateLayout(file_, l, false, datasets_, what)) Fail(what);
    if (H5Fflush(file_, H5F_SCOPE_LOCAL) < 0) Fail("cannot flush the file");
  } catch (...) {
    Release();  // no destructor runs after a constructor throws
    throw;
  }
}

Hdf5Trajectory Hdf5Trajectory::Continue(const std::string& path, const std::string& option, long keep,
                                        const std::vector<Hdf5Probe>& probes) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Hdf5Trajectory h;
  h.path_ = path;
  h.option_ = option;
  const auto refuse = [&](const std::string& why) {
    throw std::invalid_argument(option + " " + path + ": cannot continue it: " + why);
  };
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) refuse("no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) refuse("not an HDF5 file");
  {
    Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    Layout l;
    const std::string problem = file.ok() ? ReadLayout(file.get(), l) : "cannot open it";
    if (!problem.empty()) refuse(problem);
    std::vector<std::string> expected = {"t", "q", "lambda"};
    if (l.names.size() > 3 && l.names[3] == "v") expected.push_back("v");
    for (const Hdf5Probe& p : probes) expected.push_back("probes/" + p.name);
    if (l.names != expected) refuse("its probes are not those of this model");
    Handle t(H5Dopen2(file.get(), "t", H5P_DEFAULT), H5Dclose);
    if (Rows(t.get()) < keep) {
      refuse("it has " + std::to_string(Rows(t.get())) + " samples, fewer than the " + std::to_string(keep) +
             " of the checkpoint");
    }
  }
  // The kept samples in the streaming layout (uncompressed, without the ended run's summary),
  // then opened for appending.
  const std::string failure = Rewrite(path, keep, false, false);
  if (!failure.empty()) h.Fail(failure);
  {
    Handle access(StreamingAccess(), H5Pclose);
    h.file_ = access.ok() ? H5Fopen(path.c_str(), H5F_ACC_RDWR, access.get()) : -1;
  }
  Layout l;
  if (h.file_ < 0 || !ReadLayout(h.file_, l).empty()) h.Fail("cannot open it for writing");
  for (const std::string& name : l.names) {
    h.datasets_.push_back(H5Dopen2(h.file_, name.c_str(), H5P_DEFAULT));
    if (h.datasets_.back() < 0) h.Fail("cannot open its dataset " + name);
  }
  h.columns_ = l.columns;
  h.with_v_ = l.names.size() > 3 && l.names[3] == "v";
  h.rows_ = keep;
  return h;
}

Hdf5Trajectory::Hdf5Trajectory(Hdf5Trajectory&& other) noexcept { *this = std::move(other); }

Hdf5Trajectory& Hdf5Trajectory::operator=(Hdf5Trajectory&& other) noexcept {
  if (this != &other) {
    Release();
    file_ = std::exchange(other.file_, -1);
    datasets_ = std::move(other.datasets_);
    columns_ = std::move(other.columns_);
    with_v_ = other.with_v_;
    rows_ = other.rows_;
    path_ = std::move(other.path_);
    option_ = std::move(other.option_);
  }
  return *this;
}

Hdf5Trajectory::~Hdf5Trajectory() { Release(); }

void Hdf5Trajectory::Release() noexcept {
  for (hid_t d : datasets_) {
    if (d >= 0) H5Dclose(d);
  }
  datasets_.clear();
  if (file_ >= 0) H5Fclose(file_);
  file_ = -1;
}

void Hdf5Trajectory::Fail(const std::string& what) const {
  throw OutputError(option_ + " " + path_ + ": " + what + " (HDF5)");
}

void Hdf5Trajectory::Append(std::size_t dataset, const double* row) {
  const hid_t d = datasets_[dataset];
  if (!SetRows(d, rows_ + 1, columns_[dataset]) ||
      !Rows(d, dataset == 0 ? 1 : 2, columns_[dataset], rows_, 1, const_cast<double*>(row), false)) {
    Fail("cannot write a sample");
  }
}

void Hdf5Trajectory::Write(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
                           const std::vector<std::vector<double>>& probes) {
  if (file_ < 0) return;
  if (q.size() != columns_[1] || lambda.size() != columns_[2] || (with_v_ && v.size() != columns_[1])) {
    Fail("a sample of other sizes than the datasets");
  }
  Append(0, &t);
  Append(1, q.data());
  Append(2, lambda.data());
  std::size_t next = 3;
  if (with_v_) Append(next++, v.data());
  for (const std::vector<double>& p : probes) {
    if (next >= datasets_.size() || static_cast<long>(p.size()) != columns_[next]) Fail("a probe of another size");
    Append(next++, p.data());
  }
  ++rows_;
  if (H5Fflush(file_, H5F_SCOPE_LOCAL) < 0) Fail("cannot flush the file");
}

void Hdf5Trajectory::Close(const std::string& summary_json) {
  if (file_ < 0) return;
  if (!WriteStringAttribute(file_, "summary", summary_json)) Fail("cannot write the summary attribute");
  for (hid_t& d : datasets_) {
    if (H5Dclose(d) < 0) Fail("cannot close a dataset");
    d = -1;
  }
  datasets_.clear();
  const hid_t file = std::exchange(file_, -1);
  if (H5Fclose(file) < 0) Fail("cannot close the file");
  // The finished file compressed, every dataset at the samples written whole (a failed Write
  // may have extended some).
  const std::string failure = Rewrite(path_, rows_, true, true);
  if (!failure.empty()) Fail(failure + " to compress it");
}

}  // namespace ancf

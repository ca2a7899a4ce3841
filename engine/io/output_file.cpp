// Output files: regular files replaced atomically, devices and standard output written through,
// every write checked (see output_file.hpp).
#include "engine/io/output_file.hpp"

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace ancf {
namespace {

namespace fs = std::filesystem;

// Symlink hops followed before a path is taken as a loop (as the kernel's ELOOP limit).
constexpr int kMaxSymlinkHops = 40;

std::string SystemError(int error) { return std::strerror(error); }

// path with every symlink of its last component followed (a dangling link: its target, to be
// created); the folders on the way are left as they are.
fs::path FollowLinks(const fs::path& path) {
  fs::path p = path;
  for (int hop = 0; hop < kMaxSymlinkHops; ++hop) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) return p;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return p;
}

fs::path Folder(const fs::path& file) { return file.has_parent_path() ? file.parent_path() : fs::path("."); }

// The file's kind as stat(2) sees it (symlinks followed); false when it does not exist.
bool Stat(const fs::path& p, struct stat& st) { return ::stat(p.c_str(), &st) == 0; }

[[noreturn]] void Bad(const std::string& option, const std::string& path, const std::string& reason) {
  throw std::invalid_argument(option + " " + path + ": " + reason);
}

[[noreturn]] void Failed(const std::string& option, const std::string& path, const std::string& what, int error) {
  throw OutputError(option + " " + path + ": " + what + ": " + SystemError(error));
}

// Writes all of text to fd, retrying short writes and interruptions; false with errno set on
// failure.
bool WriteAll(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// Opens a device or a regular target for writing; -1 with errno set on failure.
int OpenForWriting(const fs::path& p, int flags) { return ::open(p.c_str(), O_WRONLY | O_CLOEXEC | flags, 0666); }

// The temporary that exists, for RemovePendingTemporary (a signal handler): registered as soon
// as it is created, its name copied in before the flag is set, and cleared once it is renamed or
// removed (removing it again after a rename only finds no file).
char pending_name[4096];
std::atomic<bool> pending{false};
static_assert(std::atomic<bool>::is_always_lock_free);

void RegisterPending(const std::string& name) noexcept {
  pending.store(false);
  if (name.size() >= sizeof pending_name) return;
  std::memcpy(pending_name, name.c_str(), name.size() + 1);
  pending.store(true);
}

void ClearPending() noexcept { pending.store(false); }

// A new file of a unique name beside target ("<target>.XXXXXX.tmp", created exclusively, never
// through a link) with the mode the target has (new: 0666 less the umask); -1 with errno set.
int CreateTemporary(const fs::path& target, std::string& name) {
  std::string pattern = target.string() + ".XXXXXX.tmp";
  const int fd = ::mkostemps(pattern.data(), 4, O_CLOEXEC);
  if (fd < 0) return -1;
  RegisterPending(pattern);
  name = pattern;
  struct stat st {};
  mode_t mode = 0;
  if (::stat(target.c_str(), &st) == 0) {
    mode = st.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  (void)::fchmod(fd, mode);
  return fd;
}

// 0 when folder takes a new file (probed with a unique file, removed again), else the errno.
int ProbeFolder(const fs::path& folder) {
  std::string name;
  const int fd = CreateTemporary(folder / ".ancfdae-probe", name);
  if (fd < 0) return errno;
  ::close(fd);
  ::unlink(name.c_str());
  ClearPending();
  return 0;
}

}  // namespace

OutputKind CheckOutput(const std::string& path, const std::string& option) {
  if (path.empty()) Bad(option, path, "must not be empty");
  if (path == "-") return OutputKind::kStdout;
  const fs::path target = FollowLinks(path);
  struct stat st {};
  if (Stat(target, st)) {
    if (S_ISCHR(st.st_mode)) {
      if (::access(target.c_str(), W_OK) != 0) Bad(option, path, "cannot write the device: " + SystemError(errno));
      return OutputKind::kDevice;
    }
    if (S_ISFIFO(st.st_mode)) Bad(option, path, "is a FIFO, not a file: opening it would wait for a reader");
    if (S_ISDIR(st.st_mode)) Bad(option, path, "is a folder, expected a file");
    if (!S_ISREG(st.st_mode)) Bad(option, path, "is neither a regular file nor a character device");
    if (::access(target.c_str(), W_OK) != 0) Bad(option, path, "cannot write the file: " + SystemError(errno));
  }
  // A regular file is replaced by a temporary renamed over it: its folder must take a new file.
  const fs::path folder = Folder(target);
  struct stat dir {};
  if (!Stat(folder, dir) || !S_ISDIR(dir.st_mode))
    Bad(option, path, "the folder " + folder.string() + " does not exist");
  const int error = ProbeFolder(folder);
  if (error != 0) Bad(option, path, "cannot create files in the folder " + folder.string() + ": " + SystemError(error));
  return OutputKind::kRegular;
}

void CheckOutputFolder(const fs::path& dir, const std::string& option) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    Bad(option, dir.string(), "cannot create the folder" + (ec ? " (" + ec.message() + ")" : std::string()));
  }
  const int error = ProbeFolder(dir);
  if (error != 0) Bad(option, dir.string(), "cannot create files in the folder: " + SystemError(error));
}

void CheckDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<std::pair<std::string, std::string>> seen;  // (identity, option)
  for (const auto& [option, path] : outputs) {
    if (path.empty()) continue;
    std::string identity;
    if (path == "-") {
      identity = "-";
    } else {
      const fs::path target = FollowLinks(path);
      struct stat st {};
      if (Stat(target, st) && S_ISCHR(st.st_mode)) continue;  // /dev/null and the like may be shared
      std::error_code ec;
      identity = fs::weakly_canonical(target, ec).string();
      if (ec) identity = fs::absolute(target, ec).lexically_normal().string();
    }
    for (const auto& [other, other_option] : seen) {
      if (other == identity) {
        throw std::invalid_argument(option + " " + path + ": the same file as " + other_option +
                                    (identity == "-" ? " (standard output)" : "") + "; give each output its own file");
      }
    }
    seen.emplace_back(identity, option);
  }
}

void WriteOutput(const std::string& path, const std::string& text, const std::string& option) {
  if (path == "-") {
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0) {
      Failed(option, path, "cannot write standard output", errno);
    }
    return;
  }
  const fs::path target = FollowLinks(path);
  struct stat st {};
  const bool exists = Stat(target, st);
  if (exists && !S_ISREG(st.st_mode)) {
    // A device: written through (never replaced by a regular file).
    if (!S_ISCHR(st.st_mode))
      throw OutputError(option + " " + path + ": neither a regular file nor a character device");
    const int fd = OpenForWriting(target, 0);
    if (fd < 0) Failed(option, path, "cannot open", errno);
    const bool written = WriteAll(fd, text.data(), text.size());
    const int error = errno;
    if (::close(fd) != 0 && written) Failed(option, path, "cannot close", errno);
    if (!written) Failed(option, path, "write failed", error);
    return;
  }
  // A regular file: a temporary of a unique name beside it, then renamed over the target
  // (keeping its permissions).
  std::string tmp;
  const int fd = CreateTemporary(target, tmp);
  if (fd < 0) Failed(option, path, "cannot create a temporary file beside it", errno);
  const auto fail = [&](const std::string& what, int error) {
    ::unlink(tmp.c_str());
    ClearPending();
    Failed(option, path, what, error);
  };
  if (!WriteAll(fd, text.data(), text.size())) {
    const int error = errno;
    ::close(fd);
    fail("write failed", error);
  }
  if (::close(fd) != 0) fail("cannot close " + tmp, errno);
  if (::rename(tmp.c_str(), target.c_str()) != 0) fail("cannot rename " + tmp + " over it", errno);
  ClearPending();
}

void RemovePendingTemporary() noexcept {
  if (pending.load()) ::unlink(pending_name);
}

OutputStream::OutputStream(const std::string& path, const std::string& option) : path_(path), option_(option) {
  if (path.empty()) return;
  if (path == "-") {
    fd_ = STDOUT_FILENO;
    return;
  }
  const fs::path target = FollowLinks(path);
  struct stat st {};
  if (Stat(target, st) && !S_ISREG(st.st_mode) && !S_ISCHR(st.st_mode)) {
    throw OutputError(option + " " + path + ": neither a regular file nor a character device");
  }
  fd_ = OpenForWriting(target, O_CREAT | O_TRUNC);
  if (fd_ < 0) Failed(option, path, "cannot open", errno);
  owned_ = true;
}

OutputStream OutputStream::Continue(const std::string& path, const std::string& option, long keep_lines) {
  OutputStream stream;
  stream.path_ = path;
  stream.option_ = option;
  if (path.empty()) return stream;
  if (path == "-") {
    stream.fd_ = STDOUT_FILENO;
    return stream;
  }
  const fs::path target = FollowLinks(path);
  struct stat st {};
  if (!Stat(target, st) || !S_ISREG(st.st_mode)) {
    // A device is written through; a missing file cannot hold the rows to continue.
    if (Stat(target, st) && S_ISCHR(st.st_mode)) return OutputStream(path, option);
    throw std::invalid_argument(option + " " + path + ": missing, expected the file of the run to continue");
  }
  stream.fd_ = ::open(target.c_str(), O_RDWR | O_CLOEXEC);
  if (stream.fd_ < 0) Failed(option, path, "cannot open", errno);
  stream.owned_ = true;
  // The offset after keep_lines newlines.
  off_t base = 0, offset = 0;
  long lines = 0;
  char buffer[65536];
  while (lines < keep_lines) {
    const ssize_t got = ::read(stream.fd_, buffer, sizeof buffer);
    if (got < 0) Failed(option, path, "cannot read", errno);
    if (got == 0) break;
    for (ssize_t i = 0; i < got && lines < keep_lines; ++i) {
      if (buffer[i] == '\n' && ++lines == keep_lines) offset = base + i + 1;
    }
    base += got;
  }
  if (lines < keep_lines) {
    throw std::invalid_argument(option + " " + path + ": " + std::to_string(lines) +
                                " lines, the run to continue wrote " + std::to_string(keep_lines));
  }
  if (::ftruncate(stream.fd_, offset) != 0) Failed(option, path, "cannot cut back to the rows to continue", errno);
  if (::lseek(stream.fd_, 0, SEEK_END) < 0) Failed(option, path, "cannot seek", errno);
  return stream;
}

OutputStream::OutputStream(OutputStream&& other) noexcept { *this = std::move(other); }

OutputStream& OutputStream::operator=(OutputStream&& other) noexcept {
  if (this != &other) {
    if (owned_ && fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    owned_ = std::exchange(other.owned_, false);
    path_ = std::move(other.path_);
    option_ = std::move(other.option_);
  }
  return *this;
}

OutputStream::~OutputStream() {
  if (owned_ && fd_ >= 0) ::close(fd_);
}

void OutputStream::Write(const std::string& text) {
  if (fd_ < 0) return;
  if (fd_ == STDOUT_FILENO) std::fflush(stdout);  // keep the order with what went through stdio
  // The rows so far, to cut a partial row back to when a write fails (a regular file).
  const off_t before = owned_ ? ::lseek(fd_, 0, SEEK_CUR) : -1;
  if (!WriteAll(fd_, text.data(), text.size())) {
    const int error = errno;
    if (before >= 0) (void)::ftruncate(fd_, before);
    Failed(option_, path_, "write failed", error);
  }
}

void OutputStream::Close() {
  if (!owned_ || fd_ < 0) return;
  const int fd = std::exchange(fd_, -1);
  owned_ = false;
  if (::close(fd) != 0) Failed(option_, path_, "cannot close", errno);
}

std::string CsvNumber(double v, const std::string& what) {
  if (!std::isfinite(v)) {
    throw OutputError(what + " = " +
                      (std::isnan(v) ? "nan"
                       : v > 0       ? "inf"
                                     : "-inf") +
                      ": not a finite number; nothing non-finite is written");
  }
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

CsvRow& CsvRow::operator<<(double v) { return Cell(CsvNumber(v, "CSV column " + std::to_string(cells_ + 1))); }

CsvRow& CsvRow::Cell(std::string_view text) {
  if (cells_++ > 0) text_ += ',';
  text_ += text;
  return *this;
}

}  // namespace ancf

// Output files (docs/reliability.md, section 6): the one mechanism through which the executables
// write every file. A path is standard output ("-"), a regular file (new or existing; a symlink
// is followed to its target, which is replaced, not the link), or a character device such as
// /dev/null (written through). A whole file (summary, dump, VTK frame) goes to a temporary of a
// unique name next to the target ("<target>.XXXXXX.tmp", created exclusively) and is renamed
// over it, so that an interrupted write never leaves a
// truncated file; a device or standard output is written through. A stream (CSV) is written in
// place, each row by one write of the whole row, so that a kill leaves whole rows. Every write,
// flush, close and rename is checked.
#pragma once

#include <concepts>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ancf {

// A write, close or rename that failed, naming the option, the file and the system's reason:
// an output failure (the run stops; exit 3), not bad input.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class OutputKind { kStdout, kRegular, kDevice };

// The kind of output path names, checked before any work: throws std::invalid_argument
// "<option> <path>: <reason>" (bad input) for an empty path, a FIFO (opening one would block
// until a reader comes), a folder, a socket, a missing or unwritable parent folder (a regular
// file is written as a temporary beside it), or an existing file that cannot be written.
// Leaves nothing behind (the folder is probed with a file of a unique name, removed again).
OutputKind CheckOutput(const std::string& path, const std::string& option);

// A folder of outputs (VTK frames): created when missing, and writable (probed with a file of a
// unique name that is removed again). Throws std::invalid_argument "<option> <dir>: <reason>".
void CheckOutputFolder(const std::filesystem::path& dir, const std::string& option);

// Throws std::invalid_argument when two of the (option, path) outputs name the same file (the
// same target after following symlinks; "-" is standard output and counts as one file; a
// character device such as /dev/null may be shared). Empty paths are not outputs.
void CheckDistinctOutputs(const std::vector<std::pair<std::string, std::string>>& outputs);

// Writes text as the whole content of path (see above); throws OutputError, leaving no
// temporary behind.
void WriteOutput(const std::string& path, const std::string& text, const std::string& option);

// Removes the temporary of a WriteOutput in progress, if any: async-signal-safe, for a signal
// handler that ends the process at once (no temporary survives any exit).
void RemovePendingTemporary() noexcept;

// A file written row by row (CSV). Closed (default constructed or empty path): writes nothing.
class OutputStream {
 public:
  OutputStream() = default;
  // Opens path (truncating a regular file); throws OutputError when it cannot.
  OutputStream(const std::string& path, const std::string& option);
  // Opens the file of a run to continue: keeps its first keep_lines lines (the rows up to a
  // checkpoint; rows written after it are cut off) and writes after them. Throws
  // std::invalid_argument when the file is missing or has fewer lines, OutputError when it
  // cannot be read or cut. Standard output and devices are written through.
  static OutputStream Continue(const std::string& path, const std::string& option, long keep_lines);
  OutputStream(OutputStream&& other) noexcept;
  OutputStream& operator=(OutputStream&& other) noexcept;
  OutputStream(const OutputStream&) = delete;
  OutputStream& operator=(const OutputStream&) = delete;
  ~OutputStream();

  bool is_open() const { return fd_ >= 0; }
  // Writes text whole (retrying short writes); throws OutputError on failure.
  void Write(const std::string& text);
  // Closes, checking the close; throws OutputError on failure.
  void Close();

 private:
  int fd_ = -1;
  bool owned_ = false;  // false for standard output
  std::string path_, option_;
};

// v with 17 significant digits (round trip) for a CSV cell; throws OutputError naming what for
// a NaN or infinity (no non-finite value reaches a file).
std::string CsvNumber(double v, const std::string& what);

// One CSV row, built whole before it is written: cells separated by commas, numbers by
// CsvNumber (a non-finite one is an OutputError naming its column), text as given.
class CsvRow {
 public:
  CsvRow& operator<<(double v);
  template <std::integral T>
  CsvRow& operator<<(T v) {
    return Cell(std::to_string(v));
  }
  CsvRow& operator<<(std::string_view text) { return Cell(text); }
  CsvRow& operator<<(const char* text) { return Cell(text); }
  // The row with its newline.
  std::string str() const { return text_ + "\n"; }

 private:
  CsvRow& Cell(std::string_view text);
  std::string text_;
  int cells_ = 0;
};

}  // namespace ancf

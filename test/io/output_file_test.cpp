// Output files: atomic replacement of regular files (through symlinks, leaving no temporary),
// devices written through and never replaced, FIFOs and folders refused before any work, two
// outputs on one file refused, every failed write reported (/dev/full), and no non-finite
// number formatted.
#include "engine/io/output_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <sys/stat.h>

#include <gtest/gtest.h>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ancfdae_output_file_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool IsCharacterDevice(const char* path) {
  struct stat st {};
  return ::stat(path, &st) == 0 && S_ISCHR(st.st_mode);
}

TEST(OutputFile, RegularFileIsReplacedWholeAndNoTemporaryStays) {
  const fs::path dir = Scratch("regular");
  const std::string path = (dir / "a.json").string();
  EXPECT_EQ(CheckOutput(path, "--json"), OutputKind::kRegular);
  EXPECT_FALSE(fs::exists(path));  // the check leaves nothing behind
  WriteOutput(path, "first\n", "--json");
  WriteOutput(path, "second\n", "--json");
  EXPECT_EQ(test::ReadFile(path), "second\n");
  // Nothing but the file in its folder: no temporary stays, and a file named like the old
  // temporary is not touched.
  std::ofstream(path + ".tmp") << "a user's file\n";
  WriteOutput(path, "third\n", "--json");
  EXPECT_EQ(test::ReadFile(path + ".tmp"), "a user's file\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);
  fs::remove_all(dir);
}

TEST(OutputFile, SymlinkIsFollowedToItsTarget) {
  const fs::path dir = Scratch("symlink");
  const fs::path target = dir / "target.json", link = dir / "link.json";
  std::ofstream(target) << "old\n";
  fs::create_symlink(target, link);
  WriteOutput(link.string(), "new\n", "--json");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(test::ReadFile(target), "new\n");
  // A dangling link: its target is created.
  const fs::path dangling = dir / "dangling.json", missing = dir / "missing.json";
  fs::create_symlink(missing, dangling);
  WriteOutput(dangling.string(), "made\n", "--json");
  EXPECT_TRUE(fs::is_symlink(dangling));
  EXPECT_EQ(test::ReadFile(missing), "made\n");
  fs::remove_all(dir);
}

TEST(OutputFile, DevicesAreWrittenThroughNotReplaced) {
  EXPECT_EQ(CheckOutput("/dev/null", "--json"), OutputKind::kDevice);
  WriteOutput("/dev/null", "discarded\n", "--json");
  EXPECT_TRUE(IsCharacterDevice("/dev/null"));
  OutputStream stream("/dev/null", "--csv");
  stream.Write("a,b\n");
  stream.Close();
  EXPECT_TRUE(IsCharacterDevice("/dev/null"));
}

TEST(OutputFile, EveryFailedWriteIsReported) {
  // /dev/full fails every write with ENOSPC, as a full disk does.
  try {
    WriteOutput("/dev/full", "text\n", "--json");
    ADD_FAILURE() << "no OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("--json /dev/full: write failed: No space left on device"), std::string::npos)
        << e.what();
  }
  OutputStream stream("/dev/full", "--csv");
  EXPECT_THROW(stream.Write("t,x\n"), OutputError);
  EXPECT_TRUE(IsCharacterDevice("/dev/full"));
}

TEST(OutputFile, FifosFoldersAndMissingFoldersAreBadInput) {
  const fs::path dir = Scratch("refused");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto message = [](const std::string& path) {
    try {
      CheckOutput(path, "--csv");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message(fifo.string()).find("is a FIFO"), std::string::npos);  // and returns: no open
  EXPECT_NE(message(dir.string()).find("is a folder"), std::string::npos);
  EXPECT_NE(message((dir / "no" / "such" / "x.csv").string()).find("does not exist"), std::string::npos);
  EXPECT_NE(message("/proc/ancfdae.csv").find("cannot create files in the folder /proc"), std::string::npos);
  EXPECT_NE(message("").find("must not be empty"), std::string::npos);
  EXPECT_EQ(CheckOutput("-", "--csv"), OutputKind::kStdout);
  fs::remove_all(dir);
}

TEST(OutputFile, TwoOutputsOnOneFileAreBadInput) {
  const fs::path dir = Scratch("distinct");
  const std::string a = (dir / "a.json").string(), same = (dir / "." / "a.json").string();
  EXPECT_THROW(CheckDistinctOutputs({{"--json", a}, {"--csv", same}}), std::invalid_argument);
  fs::create_symlink(dir / "a.json", dir / "b.json");
  EXPECT_THROW(CheckDistinctOutputs({{"--json", a}, {"--dump-model", (dir / "b.json").string()}}),
               std::invalid_argument);
  EXPECT_THROW(CheckDistinctOutputs({{"--json", "-"}, {"--csv", "-"}}), std::invalid_argument);
  EXPECT_NO_THROW(CheckDistinctOutputs({{"--json", "/dev/null"}, {"--csv", "/dev/null"}, {"--vtk", ""}}));
  EXPECT_NO_THROW(CheckDistinctOutputs({{"--json", a}, {"--csv", (dir / "a.csv").string()}}));
  fs::remove_all(dir);
}

TEST(OutputFile, NonFiniteNumbersAreNotWritten) {
  EXPECT_EQ(CsvNumber(0.1, "x"), "0.10000000000000001");
  EXPECT_EQ(CsvNumber(-2.0, "x"), "-2");
  EXPECT_THROW(CsvNumber(std::numeric_limits<double>::quiet_NaN(), "tip_x"), OutputError);
  EXPECT_THROW(CsvNumber(std::numeric_limits<double>::infinity(), "tip_x"), OutputError);
}

}  // namespace
}  // namespace ancf

// A full disk (docs/reliability.md, section 4.2), on a real file system: a 64 KB tmpfs mounted by
// the test when it runs as root (skipped with a message otherwise). A CSV that fills the disk
// stops the run as an output failure (exit 3) with whole rows kept; a summary that does not fit
// is an output failure too, never bad input, and no temporary file survives.
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "test/support/run_command.hpp"

namespace ancf {
namespace {

namespace fs = std::filesystem;

// A tmpfs of 64 KB at a fresh folder, unmounted again at the end of the test.
class SmallDisk {
 public:
  explicit SmallDisk(const std::string& name) : dir_(fs::temp_directory_path() / ("ancfdae_disk_" + name)) {
    umount(dir_.c_str());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    mounted_ = geteuid() == 0 && mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=64k") == 0;
  }
  ~SmallDisk() {
    if (mounted_) umount(dir_.c_str());
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  bool mounted() const { return mounted_; }
  const fs::path& dir() const { return dir_; }
  // Files in the disk whose name ends in .tmp (temporaries left behind).
  std::size_t Temporaries() const {
    std::size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) n += e.path().extension() == ".tmp" ? 1 : 0;
    return n;
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

#define REQUIRE_SMALL_DISK(disk)                                                                    \
  if (!(disk).mounted()) {                                                                          \
    GTEST_SKIP() << "needs root to mount a 64 KB tmpfs at " << (disk).dir() << " (not root, or no " \
                 << "permission to mount): the full-disk paths are tested on /dev/full instead";    \
  }

TEST(FullDisk, CsvThatFillsTheDiskStopsTheRunWithWholeRows) {
  SmallDisk disk("csv");
  REQUIRE_SMALL_DISK(disk);
  const fs::path csv = disk.dir() / "p.csv";
  // 2000 rows of about 200 bytes: 400 KB, far more than the 64 KB disk.
  const test::CommandResult r =
      test::RunExecutable("pendulum", "--integrator hht --t-end 20 --csv " + csv.string(), 120);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("pendulum: output failure: --csv " + csv.string() + ": write failed: No space left on device"),
            std::string::npos)
      << r.err;
  const std::string text = test::ReadFile(csv);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');  // cut back to its last whole row
  EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 100);
  EXPECT_EQ(disk.Temporaries(), 0u);
}

TEST(FullDisk, SummaryThatDoesNotFitIsAnOutputFailureLeavingNoTemporary) {
  SmallDisk disk("summary");
  REQUIRE_SMALL_DISK(disk);
  // The disk filled by another file first; the runner's summary then cannot be written.
  {
    const std::string fill = "head -c 65536 /dev/zero > " + (disk.dir() / "filler").string() + " 2>/dev/null";
    (void)std::system(fill.c_str());
  }
  const std::string model = std::string(ANCFDAE_SOURCE_DIR) + "/examples/clamped_beam.json";
  const test::CommandResult r = test::RunExecutable("ancfdae", "run " + model + " --out " + disk.dir().string(), 120);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("output failure"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("error:"), std::string::npos) << r.err;  // not bad input
  EXPECT_EQ(disk.Temporaries(), 0u);
}

}  // namespace
}  // namespace ancf

// Run one of the project's executables as a user would, capturing exit code, stdout and stderr.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace ancf::test {

// Folder of the scenario executables, set by CMake.
inline const std::string kBinDir = ANCFDAE_TEST_BIN_DIR;

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs "<kBinDir>/<exe> <args>" through the shell; args must be shell-quoted by the caller.
inline CommandResult RunExecutable(const std::string& exe, const std::string& args) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string tag = std::to_string(reinterpret_cast<std::uintptr_t>(&args)) + "_" + exe;
  const std::filesystem::path out = dir / ("ancfdae_test_" + tag + ".out");
  const std::filesystem::path err = dir / ("ancfdae_test_" + tag + ".err");
  const std::string cmd = kBinDir + "/" + exe + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadFile(out);
  result.err = ReadFile(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

}  // namespace ancf::test

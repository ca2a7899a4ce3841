// Run one of the project's executables as a user would, capturing exit code, stdout and stderr.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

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

// The lines of a text file (none when it is missing).
inline std::vector<std::string> Lines(const std::filesystem::path& path) {
  std::vector<std::string> lines;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A fresh, empty scratch folder <tmp>/ancfdae_<name> for one test.
inline std::filesystem::path ScratchDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ancfdae_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A CSV with a header (as the executables write it) as columns by name.
inline std::map<std::string, std::vector<double>> ReadCsv(const std::filesystem::path& path) {
  std::istringstream in(ReadFile(path));
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream header(line); std::getline(header, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<double>> columns;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (std::size_t i = 0; i < names.size() && std::getline(row, cell, ','); ++i)
      columns[names[i]].push_back(std::stod(cell));
  }
  return columns;
}

// Runs "<kBinDir>/<exe> <args>" through the shell; args must be shell-quoted by the caller.
// With timeout_seconds > 0 the command is killed after that long (coreutils timeout) and the
// exit code is then 124: a test of "never hangs" asserts the expected code instead.
inline CommandResult RunExecutable(const std::string& exe, const std::string& args, int timeout_seconds = 0) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  // Unique per process and call: CTest runs tests of one binary in parallel processes.
  static int calls = 0;
  const std::string tag = std::to_string(getpid()) + "_" + std::to_string(++calls) + "_" + exe;
  const std::filesystem::path out = dir / ("ancfdae_test_" + tag + ".out");
  const std::filesystem::path err = dir / ("ancfdae_test_" + tag + ".err");
  const std::string limit = timeout_seconds > 0 ? "timeout -k 5 " + std::to_string(timeout_seconds) + " " : "";
  const std::string cmd =
      limit + kBinDir + "/" + exe + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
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

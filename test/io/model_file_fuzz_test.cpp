// Regressions found by fuzz/model_file_fuzzer.cpp (and one found while checking what its inputs
// of at most 4 KB cannot reach): inputs that once ended in something other than a
// std::invalid_argument naming the problem (each test names the finding).
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "engine/io/model_file.hpp"
#include "test/support/model_file_errors.hpp"
#include "test/support/run_command.hpp"

namespace ancf {
namespace {

const char* const kModel = R"({
  "materials": [{"name": "steel", "E": 2.1e11, "nu": 0, "rho": 7850}],
  "bodies": [{"name": "beam", "material": "steel", "length": LENGTH, "elements": 2,
              "section": {"a0": 0.01, "a1": 0.03, "b0": 0.01, "b1": 0.03}}],
  "joints": [{"type": "clamp", "node": "beam:start"}],
  "analysis": {"type": "static"}
})";

std::string WithLength(const std::string& length) {
  std::string text = kModel;
  text.replace(text.find("LENGTH"), 6, length);
  return text;
}

// The message of the std::invalid_argument that reading and building text throws ("" if none).
std::string ErrorOf(const std::string& text) { return test::ModelFileErrorOf(text); }

// Finding: a number beyond the range of a double (2.5e308) made nlohmann::json throw
// json::out_of_range (406), not a parse error; it escaped as a "solver failure" (exit 3).
TEST(ModelFileFuzz, NumberBeyondADoubleIsInvalidJson) {
  EXPECT_EQ(ErrorOf(WithLength("1")), "");
  for (const char* number : {"2.5e308", "1e999", "-1e999"}) {
    const std::string message = ErrorOf(WithLength(number));
    EXPECT_NE(message.find("invalid JSON: "), std::string::npos) << number << ": " << message;
    EXPECT_NE(message.find(std::string("number overflow parsing '") + number + "'"), std::string::npos) << message;
  }
  EXPECT_NE(ErrorOf("[1, 2.5e308]").find("invalid JSON: "), std::string::npos);
}

TEST(ModelFileFuzz, NumberBeyondADoubleExitsTwoInTheRunner) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ancfdae_fuzz_overflow";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "m.json";
  {
    std::ofstream out(path);
    out << WithLength("1e999");
  }
  for (const std::string& command : {std::string("validate "), "run --out " + (dir / "out").string() + " "}) {
    const test::CommandResult r = test::RunExecutable("ancfdae", command + path.string());
    EXPECT_EQ(r.exit_code, 2) << command << r.err;
    EXPECT_EQ(r.err, "ancfdae: error: " + path.string() +
                         ": invalid JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'\n");
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

// Finding (not reachable by the fuzzer's inputs of at most 4 KB): a million nested arrays parsed
// (nlohmann parses iteratively), but quoting the offending value in the message (json::dump, which
// recurses) overflowed the stack: 'ancfdae validate' died with SIGSEGV.
std::string Nested(int depth, const std::string& open, const std::string& inner, const std::string& close) {
  std::string text;
  for (int i = 0; i < depth; ++i) text += open;
  text += inner;
  for (int i = 0; i < depth; ++i) text += close;
  return text;
}

TEST(ModelFileFuzz, DeepNestingIsRejectedWhileParsing) {
  const std::string limit = "invalid JSON: arrays and objects nested more than 64 levels deep (a model file needs 4)";
  EXPECT_EQ(ErrorOf(Nested(1000000, "[", "", "]")), limit);
  EXPECT_EQ(ErrorOf(Nested(1000000, "{\"a\": ", "1", "}")), limit);
  EXPECT_EQ(ErrorOf(Nested(65, "[", "", "]")), limit);
  // 64 levels (the top-level array and 63 inside it) are still read and rejected for what they are.
  EXPECT_NE(ErrorOf(Nested(64, "[", "", "]")).find("(top level): [[[[[[[["), std::string::npos);
  std::string title = WithLength("1");
  title.replace(title.find('{') + 1, 0, "\"title\": " + Nested(1000000, "[", "", "]") + ",");
  EXPECT_EQ(ErrorOf(title), limit);
}

TEST(ModelFileFuzz, DeepNestingExitsTwoInTheRunner) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "ancfdae_fuzz_deep.json";
  {
    std::ofstream out(path);
    out << Nested(1000000, "[", "", "]");
  }
  const test::CommandResult r = test::RunExecutable("ancfdae", "validate " + path.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "ancfdae: error: " + path.string() +
                       ": invalid JSON: arrays and objects nested more than 64 levels deep (a model file needs 4)\n");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ancf

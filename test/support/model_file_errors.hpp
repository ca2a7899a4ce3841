// Test helper: the message of the std::invalid_argument that reading and building a model-file
// text throws ("" if none); any other exception propagates and fails the test.
#pragma once

#include <stdexcept>
#include <string>

#include "engine/io/model_file.hpp"

namespace ancf::test {

inline std::string ModelFileErrorOf(const std::string& text) {
  try {
    BuildModel(ReadModelFileText(text));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace ancf::test

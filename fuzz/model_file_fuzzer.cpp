// libFuzzer target: the model-file reader, validator and builder (engine/io/model_file.hpp), as
// `ancfdae validate` runs them, without any analysis. The input is the text of a model file.
// Bad input must end in a std::invalid_argument (the house style); anything else is a finding:
// another exception, a crash, a sanitizer report, a hang, or a description the writer cannot
// write back (read(write(f)) must give f again).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "engine/assembly/assembly.hpp"
#include "engine/io/model_file.hpp"

namespace {

// Descriptions with more Gauss points than this in all (elements x points per element, summed
// over the bodies) are read and validated but not built: building is linear in the count and a
// legitimate 100000-element beam takes seconds (and about 1 GB), longer than a fuzz input may.
constexpr long long kMaxBuiltGaussPoints = 20000;

[[noreturn]] void Finding(const std::string& what) {
  std::cerr << "fuzz_model_file: " << what << "\n";
  std::abort();
}

long long GaussPoints(const ancf::ModelFile& file) {
  long long points = 0;
  for (const ancf::BodyEntry& b : file.bodies) {
    const ancf::Quadrature& q = b.spec.quadrature;
    points += static_cast<long long>(b.spec.elements) * q.nx * q.ny * q.nz;
  }
  return points;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ancf::ModelFile file;
  try {
    file = ancf::ReadModelFileText(text);
  } catch (const std::invalid_argument&) {
    return 0;  // rejected with a message: what bad input should get
  } catch (const std::exception& e) {
    Finding(std::string("reading threw a non-std::invalid_argument exception: ") + e.what());
  }

  // The writer's output must read back to the same description.
  const std::string written = ancf::WriteModelFile(file).dump();
  try {
    if (ancf::WriteModelFile(ancf::ReadModelFileText(written)).dump() != written) {
      Finding("write(read(write(f))) differs from write(f): " + written);
    }
  } catch (const std::exception& e) {
    Finding(std::string("the writer's output does not read back: ") + e.what() + "\n" + written);
  }

  try {
    if (GaussPoints(file) > kMaxBuiltGaussPoints) {
      ancf::ValidateModelFile(file);
      return 0;
    }
    const ancf::BuiltModel built = ancf::BuildModel(file);
    const ancf::Assembly assembly(built.model);
    if (file.analysis.type == ancf::AnalysisType::kDynamic) {
      ancf::DynamicSettings dynamic = file.analysis.dynamic;
      ancf::Validate(dynamic, built.model.num_dofs());
    }
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const std::exception& e) {
    Finding(std::string("validating or building threw a non-std::invalid_argument exception: ") + e.what());
  }
  return 0;
}

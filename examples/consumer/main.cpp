// Build a tapered cantilever, solve its statics under a tip moment and print the tip: the
// smallest program that links the installed ancfdae library.
#include <cstdio>
#include <memory>

#include "constraints/clamp.hpp"
#include "engine/assembly/assembly.hpp"
#include "engine/model/kinematics.hpp"
#include "engine/statics/statics.hpp"

int main() {
  ancf::Model model;
  ancf::TaperedBeamSpec beam;  // 1 m, 10 mm -> 30 mm square, steel
  beam.elements = 16;
  beam.material.nu = 0.0;
  model.AddTaperedBeam(beam);
  const int tip = model.num_nodes() - 1;
  model.AddConstraint(ancf::MakeClamp(0, model.node_reference(0)));
  model.AddNodalMoment({tip, ancf::Vec3(0.0, 0.0, 1.09038), {}});
  const ancf::Assembly assembly(model);
  const ancf::StaticResult result = ancf::SolveStatics(assembly);
  if (!result.report.ok()) {
    std::fprintf(stderr, "consumer: %s\n", result.report.message.c_str());
    return 3;
  }
  const ancf::Vec3 r = ancf::NodePosition(result.q, tip);
  std::printf("tip at (%.9f, %.9f, %.9f) m after %ld Newton iterations\n", r.x(), r.y(), r.z(),
              result.report.iterations);
  return 0;
}

// element: the matrices of one tapered ANCF beam element as JSON (mass, gravity force, internal
// force, stiffness, strain energy), for inspection and comparison with other codes. The element
// lies along x from the origin with unit gradients; --perturb moves single coordinates. The
// options and the computation are in element.hpp (shared with the option fuzzer).
#include "scenarios/common/cli.hpp"
#include "scenarios/element/element.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Matrices of one tapered ANCF beam element, as JSON", "element"};
  ancf::element_cli::Options o;
  ancf::element_cli::AddOptions(app, o);
  return ancf::cli::Run(app, argc, argv, [&]() {
    const int code = ancf::element_cli::Run(o);
    // The element's forces are evaluated at rest: the material's damping never acts.
    ancf::cli::WarnIgnored(app, {"--damping"}, "to the element at rest (no velocities)");
    return code;
  });
}

# Executables: one per scenario, sharing the option vocabulary of docs/scenarios.md, section 1 (scenarios/common).
add_library(ancfdae_cli STATIC common/cli.cpp common/runner.cpp)
target_link_libraries(ancfdae_cli PUBLIC ancfdae::engine CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE ancfdae_warnings)

function(ancfdae_scenario name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ancfdae_cli ancfdae_warnings)
endfunction()

# The element executable's options and computation, shared with fuzz/element_cli_fuzzer.cpp.
add_library(ancfdae_element_cli STATIC element/element.cpp)
target_link_libraries(ancfdae_element_cli PUBLIC ancfdae_cli PRIVATE ancfdae_warnings)

ancfdae_scenario(element element/main.cpp)
target_link_libraries(element PRIVATE ancfdae_element_cli)
ancfdae_scenario(clamped_beam clamped_beam/main.cpp)
ancfdae_scenario(pendulum pendulum/main.cpp)
ancfdae_scenario(modal modal/main.cpp)
ancfdae_scenario(ancfdae ancfdae/main.cpp)
ancfdae_scenario(slider_crank slider_crank/main.cpp)
ancfdae_scenario(bent_cantilever bent_cantilever/main.cpp)
ancfdae_scenario(spin_up spin_up/main.cpp)

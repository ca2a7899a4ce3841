# GoogleTest suite: mirrors engine/ (and constraints/), plus test/scenarios/ for the executables.
include(GoogleTest)
add_executable(ancfdae_tests
  element/quadrature_test.cpp
  element/material_test.cpp
  element/shape_functions_test.cpp
  element/beam_element_test.cpp
  element/kernel_test.cpp
  scenarios/element_cli_test.cpp
  assembly/assembly_test.cpp
  assembly/equation_of_motion_test.cpp
  linalg/pattern_test.cpp
  assembly/allocation_test.cpp
  assembly/distributed_force_test.cpp
  linalg/klu_solver_test.cpp
  linalg/kkt_system_test.cpp
  linalg/block_lu_test.cpp
  model/model_test.cpp
  model/time_function_test.cpp
  model/rigid_body_test.cpp
  model/curved_beam_test.cpp
  statics/statics_test.cpp
  statics/enhanced_validation_test.cpp
  theory/beam_theory_test.cpp
  scenarios/clamped_beam_cli_test.cpp
  scenarios/pendulum_cli_test.cpp
  scenarios/slider_crank_cli_test.cpp
  scenarios/bent_cantilever_cli_test.cpp
  scenarios/spin_up_cli_test.cpp
  scenarios/modal_cli_test.cpp
  scenarios/vtk_output_test.cpp
  scenarios/determinism_test.cpp
  scenarios/interruption_test.cpp
  scenarios/disk_full_test.cpp
  scenarios/golden_output_test.cpp
  dynamics/generalized_alpha_test.cpp
  dynamics/ggl_residual_test.cpp
  dynamics/ida_test.cpp
  dynamics/rigid_body_dynamics_test.cpp
  dynamics/multibody_test.cpp
  dynamics/integrator_crosscheck_test.cpp
  modal/modal_test.cpp
  analysis/analysis_test.cpp
  analysis/stop_test.cpp
  io/model_file_test.cpp
  io/output_file_test.cpp
  io/model_file_fuzz_test.cpp
  scenarios/element_fuzz_test.cpp
  scenarios/ancfdae_cli_test.cpp
  scenarios/failure_paths_test.cpp
  scenarios/bad_input_catalogue_test.cpp
)
target_include_directories(ancfdae_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(ancfdae_tests PRIVATE ANCFDAE_TEST_BIN_DIR="$<TARGET_FILE_DIR:element>")
# Model-file tests read examples/ from the source tree.
target_compile_definitions(ancfdae_tests PRIVATE ANCFDAE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The golden-output test compares to the last digit only in the build its outputs came from.
target_compile_definitions(ancfdae_tests PRIVATE
  ANCFDAE_BUILD_ID="${CMAKE_CXX_COMPILER_ID} ${CMAKE_BUILD_TYPE} native=${ANCFDAE_NATIVE}")
target_link_libraries(ancfdae_tests PRIVATE ancfdae::engine GTest::gtest_main nlohmann_json::nlohmann_json
  ancfdae_warnings)
add_dependencies(ancfdae_tests element clamped_beam pendulum modal slider_crank bent_cantilever spin_up ancfdae)
add_subdirectory(constraints)
gtest_discover_tests(ancfdae_tests DISCOVERY_TIMEOUT 60)
# The include graph points down the layers (scripts/check-layers.sh).
add_test(NAME include_layers COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layers.sh)
# The kernels' copies per instruction set (the element kernel, engine/element/kernel.hpp, and the
# dense-block LU, engine/linalg/block_lu_kernels.hpp) share no symbol.
set(kernel_objects "")
foreach(isa IN LISTS ancfdae_kernel_isas)
  list(APPEND kernel_objects $<TARGET_OBJECTS:ancfdae_kernel_${isa}> $<TARGET_OBJECTS:ancfdae_block_lu_${isa}>)
endforeach()
add_test(NAME kernel_symbols COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-kernel-symbols.sh ${kernel_objects})
# The sources follow .clang-format (scripts/check-format.sh); clang-format is one of the Debian
# packages scripts/install-deps.sh installs.
find_program(ANCFDAE_CLANG_FORMAT clang-format)
if(ANCFDAE_CLANG_FORMAT)
  add_test(NAME clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
endif()
# tools/plot.py plots any CSV by column names (python3-matplotlib from scripts/install-deps.sh).
add_test(NAME plot_columns COMMAND bash ${PROJECT_SOURCE_DIR}/test/io/plot_columns_test.sh
  $<TARGET_FILE_DIR:ancfdae> ${PROJECT_SOURCE_DIR})
# The Python package's tests (pytest from python3-pytest), one CTest test per file, against the
# package in the build tree and the executables beside it.
if(ANCFDAE_PYTHON)
  file(GLOB ANCFDAE_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${ANCFDAE_PYTHON_TESTS})
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${ANCFDAE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;ANCFDAE_BIN_DIR=$<TARGET_FILE_DIR:ancfdae>;ANCFDAE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()

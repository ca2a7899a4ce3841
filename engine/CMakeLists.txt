# The library ancfdae::engine: element kernels and (later) model, assembly and solvers.
add_library(ancfdae_engine
  element/material.cpp
  element/quadrature.cpp
  element/shape_functions.cpp
  element/beam_element.cpp
  io/format.cpp
  io/model_file.cpp
  model/time_function.cpp
  model/loads.cpp
  model/model.cpp
  model/kinematics.cpp
  assembly/pattern.cpp
  assembly/assembly.cpp
  assembly/threads.cpp
  assembly/constraint_rank.cpp
  sundials/sundials.cpp
  statics/statics.cpp
  theory/beam_theory.cpp
  linalg/klu_solver.cpp
  dynamics/trajectory.cpp
  dynamics/initial_conditions.cpp
  dynamics/ggl_residual.cpp
  dynamics/ida_integrator.cpp
  modal/modal.cpp
  io/vtk_writer.cpp
  dynamics/generalized_alpha.cpp
)
add_library(ancfdae::engine ALIAS ancfdae_engine)
set_target_properties(ancfdae_engine PROPERTIES OUTPUT_NAME ancfdae EXPORT_NAME engine)
target_include_directories(ancfdae_engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ancfdae>)
target_compile_definitions(ancfdae_engine PUBLIC ANCFDAE_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(ancfdae_engine
  PUBLIC Eigen3::Eigen SUNDIALS::ida SUNDIALS::kinsol SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
         SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsoldense SUNDIALS::sunlinsolklu SUNDIALS::KLU
         Spectra::Spectra
  PRIVATE ancfdae_warnings)
# Model files (engine/io/model_file) are read and written with nlohmann-json.
target_link_libraries(ancfdae_engine PUBLIC nlohmann_json::nlohmann_json)
# Threads of the element loops (engine/assembly/threads.hpp): OpenMP when the compiler has it
# (g++ always: libgomp), else one thread.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(ancfdae_engine PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(ancfdae_engine PRIVATE ANCFDAE_HAVE_OPENMP)
endif()
set(ANCFDAE_WITH_OPENMP ${OpenMP_CXX_FOUND} PARENT_SCOPE)

# The library ancfdae::engine: element kernels and (later) model, assembly and solvers.
add_library(ancfdae_engine
  element/material.cpp
  element/quadrature.cpp
  element/shape_functions.cpp
  element/beam_element.cpp
  io/format.cpp
)
add_library(ancfdae::engine ALIAS ancfdae_engine)
set_target_properties(ancfdae_engine PROPERTIES OUTPUT_NAME ancfdae EXPORT_NAME engine)
target_include_directories(ancfdae_engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_definitions(ancfdae_engine PUBLIC ANCFDAE_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(ancfdae_engine
  PUBLIC Eigen3::Eigen
  PRIVATE ancfdae_warnings)

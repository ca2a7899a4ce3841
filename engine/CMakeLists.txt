# The library ancfdae::engine, listed layer by layer from the bottom (docs/architecture.md;
# scripts/check-layers.sh keeps the includes pointing down).
add_library(ancfdae_engine
  base/format.cpp
  base/errors.cpp
  base/names.cpp
  base/stop.cpp
  base/isa.cpp
  linalg/pattern.cpp
  linalg/klu_solver.cpp
  linalg/block_lu.cpp
  linalg/kkt_system.cpp
  element/material.cpp
  element/quadrature.cpp
  element/shape_functions.cpp
  element/kernel.cpp
  element/beam_element.cpp
  model/time_function.cpp
  model/loads.cpp
  model/constraint.cpp
  model/force_element.cpp
  model/bilinear_constraint.cpp
  model/rigid_body.cpp
  model/beam_shape.cpp
  model/model.cpp
  model/kinematics.cpp
  theory/beam_theory.cpp
  assembly/threads.cpp
  assembly/assembly.cpp
  assembly/constraint_rank.cpp
  assembly/scales.cpp
  assembly/equation_of_motion.cpp
  sundials/sundials.cpp
  statics/statics.cpp
  dynamics/trajectory.cpp
  dynamics/initial_conditions.cpp
  dynamics/ggl_residual.cpp
  dynamics/ida_integrator.cpp
  dynamics/generalized_alpha.cpp
  modal/modal.cpp
  analysis/analysis.cpp
  io/json_reader.cpp
  io/model_kinds.cpp
  io/model_reader.cpp
  io/checkpoint.cpp
  io/model_writer.cpp
  io/model_builder.cpp
  io/output_file.cpp
  io/vtk_writer.cpp
  io/hdf5_writer.cpp
)
add_library(ancfdae::engine ALIAS ancfdae_engine)
# The element kernel, compiled once per instruction set into the library and chosen at run time
# (engine/element/kernel.hpp); a native build has one copy, for the build machine. The flags
# match the CPU features kernel.cpp checks.
if(ANCFDAE_NATIVE)
  set(ancfdae_kernel_isas native)
  target_compile_definitions(ancfdae_engine PRIVATE ANCFDAE_KERNEL_NATIVE)
else()
  set(ancfdae_kernel_isas sse2 avx2 avx512)
endif()
set(ancfdae_kernel_flags_avx2 -mavx2 -mfma)
# g++ 12 warns inside its own avx512fintrin.h on Eigen's masked AVX-512 loads and stores (an
# uninitialized _mm512_undefined_pd; a 512-bit masked access to a 4-double array): false
# positives of intrinsics, so those warnings are off where AVX-512 is on. The same source is
# compiled with every warning in the sse2 copy.
set(ancfdae_avx512_warnings $<$<CXX_COMPILER_ID:GNU>:-Wno-uninitialized -Wno-maybe-uninitialized -Wno-array-bounds>)
set(ancfdae_kernel_flags_avx512 -mavx512f -mavx512dq -mavx512vl -mavx512bw -mavx2 -mfma ${ancfdae_avx512_warnings})
set(ancfdae_kernel_flags_native ${ancfdae_avx512_warnings})
# A copy is a small translation unit, and g++ limits the growth by inlining to a share of the
# unit (inline-unit-growth, 40 %): that stopped it inlining Eigen's fixed-size products, which
# measured the SSE2 internal force at 586 ns instead of 429 ns (bench_element). 400 % inlines
# them as in the library's larger units. The copies are pure arithmetic and compile without
# exceptions, so that Eigen emits no std::bad_alloc code into them (kernel_symbols).
foreach(isa IN LISTS ancfdae_kernel_isas)
  # The dense-block LU's numerical part (engine/linalg/block_lu_kernels.hpp), the same way.
  foreach(copy IN ITEMS element/kernel linalg/block_lu)
    get_filename_component(name ${copy} NAME)
    add_library(ancfdae_${name}_${isa} OBJECT ${copy}_${isa}.cpp)
    target_include_directories(ancfdae_${name}_${isa} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_options(ancfdae_${name}_${isa} PRIVATE ${ancfdae_kernel_flags_${isa}} -fno-exceptions
                           $<$<CXX_COMPILER_ID:GNU>:--param=inline-unit-growth=400>)
    target_link_libraries(ancfdae_${name}_${isa} PRIVATE Eigen3::Eigen ancfdae_warnings)
    target_sources(ancfdae_engine PRIVATE $<TARGET_OBJECTS:ancfdae_${name}_${isa}>)
  endforeach()
endforeach()
set(ancfdae_kernel_isas ${ancfdae_kernel_isas} PARENT_SCOPE)  # for the test kernel_symbols
set_target_properties(ancfdae_engine PROPERTIES OUTPUT_NAME ancfdae EXPORT_NAME engine)
target_include_directories(ancfdae_engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ancfdae>)
target_compile_definitions(ancfdae_engine PUBLIC ANCFDAE_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(ancfdae_engine
  PUBLIC Eigen3::Eigen SUNDIALS::ida SUNDIALS::kinsol SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
         SUNDIALS::sunlinsoldense SUNDIALS::KLU
         Spectra::Spectra
  PRIVATE ancfdae_warnings)
# Expression time functions (engine/model/time_function) are parsed by muparser.
target_link_libraries(ancfdae_engine PRIVATE muparser::muparser)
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
# HDF5 trajectories (engine/io/hdf5_writer): serial libhdf5, selected by its pkg-config name
# (libsundials-dev pulls in the MPI build, which the bare hdf5.pc may point at).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
target_link_libraries(ancfdae_engine PRIVATE PkgConfig::HDF5)

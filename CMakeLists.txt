# ancfdae: flexible multibody dynamics with tapered ANCF beam elements.
cmake_minimum_required(VERSION 3.18)
project(ancfdae VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release by default)" FORCE)
endif()

option(ANCFDAE_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(ANCFDAE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ANCFDAE_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(ANCFDAE_NATIVE "Compile for this machine's CPU (-march=native), as Chrono does by default; not portable" OFF)
if(ANCFDAE_NATIVE)
  add_compile_options(-march=native)
endif()
option(ANCFDAE_PYTHON "Build the Python package ancfdae (python/; pybind11, numpy; on in scripts/build.sh)" OFF)
if(ANCFDAE_PYTHON)
  # The static libraries link into the Python extension module.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
option(ANCFDAE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (tests run under them in CI)" OFF)
option(ANCFDAE_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies ANCFDAE_SANITIZE)" OFF)
if(ANCFDAE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ANCFDAE_FUZZ needs clang for libFuzzer, but the C++ compiler is ${CMAKE_CXX_COMPILER_ID} "
                      "(${CMAKE_CXX_COMPILER}): configure a fresh build folder with -DCMAKE_CXX_COMPILER=clang++ "
                      "(Debian packages clang and libclang-rt-14-dev)")
endif()
if(ANCFDAE_SANITIZE OR ANCFDAE_FUZZ)
  # No recovery: the first report aborts the process, so a test or fuzz run with a report fails.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ANCFDAE_FUZZ)
  # Coverage instrumentation for libFuzzer in every target; only fuzz/ links libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(SUNDIALS 6.4 REQUIRED CONFIG
  COMPONENTS ida kinsol nvecserial sunmatrixdense sunlinsoldense)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(spectra 1.0 REQUIRED CONFIG)
find_package(muparser 2.3 REQUIRED CONFIG)

# Warning flags shared by every target of the project.
add_library(ancfdae_warnings INTERFACE)
target_compile_options(ancfdae_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${ANCFDAE_WERROR}>:-Werror>)

include(GNUInstallDirs)
add_subdirectory(engine)
add_subdirectory(constraints)
add_subdirectory(scenarios)
if(ANCFDAE_PYTHON)
  add_subdirectory(python)
endif()

# Installable package: `cmake --install` puts the library, the headers (under
# include/ancfdae, keeping the engine/ and constraints/ folders) and ancfdaeConfig.cmake in
# place, so that find_package(ancfdae CONFIG) and target_link_libraries(app ancfdae::engine) work.
include(CMakePackageConfigHelpers)
install(TARGETS ancfdae_engine ancfdae_warnings EXPORT ancfdaeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY engine constraints DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ancfdae
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT ancfdaeTargets NAMESPACE ancfdae:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ancfdae)
configure_package_config_file(cmake/ancfdaeConfig.cmake.in ${PROJECT_BINARY_DIR}/ancfdaeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ancfdae)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ancfdaeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ancfdaeConfig.cmake ${PROJECT_BINARY_DIR}/ancfdaeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ancfdae)

if(ANCFDAE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  add_subdirectory(test)
endif()
if(ANCFDAE_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()
if(ANCFDAE_FUZZ)
  add_subdirectory(fuzz)
endif()

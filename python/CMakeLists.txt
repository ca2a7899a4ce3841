# The Python package ancfdae: python/ancfdae/*.py and the compiled _ancfdae extension, laid out in
# ${PROJECT_BINARY_DIR}/python/ancfdae (importable with PYTHONPATH=build/python) and installed
# into PREFIX/lib/python3.X/dist-packages (X: the minor version of the interpreter), where Debian's
# Python looks for packages of /usr/local without PYTHONPATH.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(ANCFDAE_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
set(ANCFDAE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/ancfdae)
# NO_EXTRAS: no LTO, which would double the link time of a module that only calls the engine.
pybind11_add_module(_ancfdae NO_EXTRAS module.cpp)
target_link_libraries(_ancfdae PRIVATE ancfdae_cli ancfdae_warnings)
set_target_properties(_ancfdae PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ANCFDAE_PYTHON_DIR})

file(GLOB ANCFDAE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ancfdae/*.py)
set(copied)
foreach(source ${ANCFDAE_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${ANCFDAE_PYTHON_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${ANCFDAE_PYTHON_DIR}/${name}
    DEPENDS ${source})
  list(APPEND copied ${ANCFDAE_PYTHON_DIR}/${name})
endforeach()
add_custom_target(ancfdae_python ALL DEPENDS ${copied} _ancfdae)

install(TARGETS _ancfdae LIBRARY DESTINATION ${ANCFDAE_PYTHON_INSTALL_DIR}/ancfdae)
install(FILES ${ANCFDAE_PYTHON_SOURCES} DESTINATION ${ANCFDAE_PYTHON_INSTALL_DIR}/ancfdae)
set(ANCFDAE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
# `ancfdae sweep` runs `python3 -m ancfdae sweep` with this build's package.
target_compile_definitions(ancfdae PRIVATE ANCFDAE_PYTHON_EXECUTABLE="${Python3_EXECUTABLE}"
  ANCFDAE_PYTHON_PACKAGE_DIR="${PROJECT_BINARY_DIR}/python")
add_dependencies(ancfdae ancfdae_python)

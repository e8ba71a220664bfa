# The Python package `coba` (docs/python.md): the extension coba._coba and the
# pure-Python files of coba/, laid out in ${PROJECT_BINARY_DIR}/python/coba so
# that PYTHONPATH=build/python python3 -c 'import coba' works after a build.
# Layer 6: it binds every module. Built only when pybind11 (Debian's
# pybind11-dev) is found and not under the sanitizers (an ASan extension
# cannot be loaded by a plain python3).
if(COBA_SANITIZE)
  message(STATUS "coba: Python package not built (COBA_SANITIZE)")
  return()
endif()

# The python3 on PATH may be a pyenv shim that sees no Debian packages.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the coba package is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "coba: Python package not built (no Python3 development files or pybind11)")
  return()
endif()

set(coba_python_dir ${PROJECT_BINARY_DIR}/python/coba)
pybind11_add_module(_coba src/module.cpp src/core.cpp src/study.cpp src/temporal.cpp src/sim.cpp)
target_link_libraries(_coba PRIVATE coba::model coba::verify coba::solver coba::proofs coba::study coba::temporal coba::sim fmt::fmt)
set_target_properties(_coba PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${coba_python_dir})
coba_warnings(_coba)

set(coba_python_files __init__.py _errors.py _files.py testing.py distributed.py temporal.py sim.py _coba.pyi temporal.pyi sim.pyi py.typed)
foreach(f ${coba_python_files})
  configure_file(coba/${f} ${coba_python_dir}/${f} COPYONLY)
endforeach()

# Debian's layout under the prefix (/usr: /usr/lib/python3/dist-packages).
set(COBA_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
  "Where `cmake --install` puts the coba Python package (relative: under the prefix)")
install(TARGETS _coba LIBRARY DESTINATION ${COBA_PYTHON_INSTALL_DIR}/coba)
list(TRANSFORM coba_python_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/coba/)
install(FILES ${coba_python_files} DESTINATION ${COBA_PYTHON_INSTALL_DIR}/coba)

# pytest over the Python package (python/, docs/python.md), with Debian's python3.
set(coba_python_test_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python;COBA_EXE=$<TARGET_FILE:coba>;COBA_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME python_core COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
  --ignore=${CMAKE_CURRENT_SOURCE_DIR}/test_distributed.py ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_core PROPERTIES ENVIRONMENT "${coba_python_test_env}" LABELS no-sanitize TIMEOUT 180)

# A real Dask LocalCluster of 2 worker processes (docs/distributed.md).
add_test(NAME python_distributed COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
  ${CMAKE_CURRENT_SOURCE_DIR}/test_distributed.py)
set_tests_properties(python_distributed PROPERTIES ENVIRONMENT "${coba_python_test_env}" LABELS no-sanitize TIMEOUT 300)

# The example a reader copies to test an allocator of their own: it must pass
# as shipped (its test of the broken variant expects the bug to be found).
add_test(NAME example_python_allocator COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
  ${PROJECT_SOURCE_DIR}/data/examples/python/test_my_allocator.py)
set_tests_properties(example_python_allocator PROPERTIES ENVIRONMENT "${coba_python_test_env}" LABELS no-sanitize TIMEOUT 180)

# `import coba` from an installed prefix (cmake --install, the package in
# COBA_PYTHON_INSTALL_DIR under it), not from the build tree.
set(coba_python_prefix ${CMAKE_CURRENT_BINARY_DIR}/install-test)
add_test(NAME python_install COMMAND /bin/sh -c
  "rm -rf \"$0\" && \"$1\" --install \"$2\" --prefix \"$0\" >/dev/null && cd / && PYTHONPATH=\"$0/$3\" /usr/bin/python3 -c 'import coba, sys; assert coba.__file__.startswith(sys.argv[1]), coba.__file__; import coba.testing, coba.distributed, coba.sim, coba.temporal; assert coba.generate(1).validate() == []; assert coba.sim.table1()' \"$0\""
  ${coba_python_prefix} ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${COBA_PYTHON_INSTALL_DIR})
set_tests_properties(python_install PROPERTIES LABELS no-sanitize TIMEOUT 120)

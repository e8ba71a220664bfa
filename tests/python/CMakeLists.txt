# pytest over the Python package (python/, docs/python.md), with Debian's python3.
add_test(NAME python_core COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_core PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;COBA_EXE=$<TARGET_FILE:coba>;COBA_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  LABELS no-sanitize TIMEOUT 120)

coba_test(test_proofs
  SOURCES test_endpoint_algebra.cpp test_qcn_checker.cpp
  DEPS coba::proofs)

# Clearing certificates: written by solver/ (linked by the test only: coba::proofs does not
# use it), checked by proofs/, and `coba proof check` run as a user would.
coba_test(test_clearing_checker SOURCES test_clearing_checker.cpp DEPS coba::proofs coba::solver coba::model)
target_compile_definitions(test_clearing_checker PRIVATE COBA_EXE="$<TARGET_FILE:coba>")
add_dependencies(test_clearing_checker coba)

coba_test(test_proofs
  SOURCES test_endpoint_algebra.cpp test_qcn_checker.cpp
  DEPS coba::proofs)

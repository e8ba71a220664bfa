# The independent proof checker: shares no code with coba::temporal.
coba_module(proofs
  SOURCES
    src/endpoint_algebra.cpp src/qcn_checker.cpp)

# The independent proof checkers: they share no code with coba::temporal (only the
# bit order of temporal/relation.hpp, through model's types) nor with coba::solver.
coba_module(proofs
  SOURCES
    src/endpoint_algebra.cpp src/qcn_checker.cpp src/clearing_checker.cpp
  DEPS coba::model coba::verify
  PRIVATE_DEPS fmt::fmt)

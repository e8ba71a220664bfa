coba_module(solver
  SOURCES src/clearing.cpp src/branch_and_bound.cpp src/certificate.cpp
  DEPS coba::model coba::temporal
  PRIVATE_DEPS fmt::fmt)

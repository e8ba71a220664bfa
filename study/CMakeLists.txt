# Layer 4, beside proofs: the gap study's engine; for now its process runner
# (bounded child processes for external allocators, POSIX).
coba_module(study
  SOURCES src/process.cpp
  PRIVATE_DEPS fmt::fmt)

# The gap study's engine (docs/gap-study.md): methods — built-in or a user's
# command (docs/external-allocators.md) — run on instances, judged by verify/
# against the exact solver, summarised, and shrunk when they misbehave.
# Layer 4: uses solver, heuristic and verify; the CLI and other front ends
# (apps/, a Python package, a distributed runner) use it.
find_package(Threads REQUIRED)
coba_module(study
  SOURCES
    src/process.cpp src/method.cpp src/external.cpp src/study.cpp src/shrink.cpp src/report.cpp src/shard.cpp src/packed_rows.cpp
  DEPS coba::solver coba::heuristic coba::verify coba::model nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt Threads::Threads)

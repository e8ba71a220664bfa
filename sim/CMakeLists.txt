# The disaster-response simulation of the paper's §5 (docs/sim.md): config,
# world, lossy communication and sub-networks, sites and their task trees,
# coordination, traces. Layer 5: uses the modules below it.
find_package(Threads REQUIRED)
# `coba tune` (src/tune.cpp). Two NLoptConfig.cmake are installed (C and C++);
# name the C++ one's folder, or a bare find_package may pick either.
find_package(NLopt 2.7 CONFIG REQUIRED PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx NO_DEFAULT_PATH)
coba_module(sim
  SOURCES
    src/config.cpp src/random.cpp src/comm.cpp src/team.cpp src/site.cpp src/trace.cpp src/world.cpp src/coordination.cpp src/simulation.cpp src/report.cpp src/sweep.cpp src/sweep_report.cpp src/tune.cpp
  DEPS coba::heuristic coba::model coba::temporal Threads::Threads
  PRIVATE_DEPS nlohmann_json::nlohmann_json fmt::fmt NLopt::nlopt_cxx)

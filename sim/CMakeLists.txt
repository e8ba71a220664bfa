# The disaster-response simulation of the paper's §5 (docs/sim.md): config,
# world, lossy communication and sub-networks, sites and their task trees,
# coordination, traces. Layer 5: uses the modules below it.
find_package(Threads REQUIRED)
coba_module(sim
  SOURCES
    src/config.cpp src/random.cpp src/comm.cpp src/team.cpp src/site.cpp src/trace.cpp src/world.cpp src/coordination.cpp src/simulation.cpp src/sweep.cpp
  DEPS coba::heuristic coba::model coba::temporal Threads::Threads
  PRIVATE_DEPS nlohmann_json::nlohmann_json fmt::fmt)

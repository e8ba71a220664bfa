coba_module(temporal
  SOURCES
    src/relation.cpp src/semantics.cpp src/algebra.cpp src/network.cpp
    src/path_consistency.cpp src/solve.cpp src/nogood_store.cpp src/proof_writer.cpp
    src/io_gqr.cpp src/io_json.cpp src/generate.cpp src/stn.cpp src/dtp.cpp src/metric.cpp src/local_search.cpp
  DEPS coba::io nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)

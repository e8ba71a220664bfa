find_package(Eigen3 3.4 REQUIRED NO_MODULE)

coba_module(model
  SOURCES
    src/indexed.cpp src/json_io.cpp src/validate.cpp src/load.cpp src/cost_model.cpp
    src/tree_network.cpp src/generate.cpp src/schedule.cpp
  DEPS coba::temporal Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json fmt::fmt)

coba_module(verify
  SOURCES src/relations.cpp src/check.cpp src/json.cpp src/gantt.cpp
  DEPS coba::model
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json)

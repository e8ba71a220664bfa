coba_module(io
  SOURCES src/input_error.cpp src/input.cpp src/json.cpp src/number.cpp
  DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)

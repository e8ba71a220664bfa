// Reading the scenario of a simulation command (`coba sim`, `sweep`, `tune`).
#pragma once

#include <iostream>
#include <optional>
#include <string>

#include "coba/sim/config.hpp"

namespace coba::apps {

/// The config file's values over Table 1's defaults (an empty path: the
/// defaults), or nullopt after printing every error on stderr as
/// "<command>: <file>: at <JSON path>: ...".
inline std::optional<sim::SimConfig> load_sim_config(const std::string& path, const char* command) {
  if (path.empty()) return sim::SimConfig{};
  const sim::ConfigRead read = sim::read_config_file(path);
  if (!read.ok()) {
    std::cerr << command << ": " << read.describe() << '\n';
    return std::nullopt;
  }
  return read.config;
}

}  // namespace coba::apps

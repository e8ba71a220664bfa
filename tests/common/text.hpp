// Small helpers of the tests that drive the `coba` executable: a file's
// bytes, and whether a text holds a part.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace coba::testing {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace coba::testing

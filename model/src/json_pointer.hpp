// JSON pointers (RFC 6901) built member by member, for messages that say where.
#pragma once

#include <cstddef>
#include <string>

namespace coba::model::detail {

inline std::string escape_token(const std::string& key) {
  std::string out;
  for (const char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

inline std::string at(const std::string& path, const std::string& key) { return path + "/" + escape_token(key); }
inline std::string at(const std::string& path, std::size_t index) { return path + "/" + std::to_string(index); }

}  // namespace coba::model::detail

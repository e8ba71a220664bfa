// JSON pointers (RFC 6901) built member by member, for messages that say where.
#pragma once

#include <cstddef>
#include <string>

#include "coba/io/json.hpp"

namespace coba::model::detail {

inline std::string at(const std::string& path, const std::string& key) { return path + "/" + io::pointer_token(key); }
inline std::string at(const std::string& path, std::size_t index) { return path + "/" + std::to_string(index); }

}  // namespace coba::model::detail

#include "coba/io/input_error.hpp"

namespace coba::io {

std::string InputError::describe() const {
  std::string out = source;
  if (line > 0) out += ":" + std::to_string(line);
  if (!path.empty()) out += ": at " + path;
  return out + ": " + message;
}

}  // namespace coba::io

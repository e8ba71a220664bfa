// Where and why an input could not be read: the one error type of every
// reader in coba (networks, instances, allocations, configs, proofs).
#pragma once

#include <string>

namespace coba::io {

/// `line` is 1-based (0: no line, e.g. a missing file); `path` is a JSON
/// pointer for JSON input (empty otherwise). Invariant: message empty ⇔ no error.
struct InputError {
  std::string source;
  int line = 0;
  std::string path;
  std::string message;
  /// "file:line: message" (or "file: at /json/path: message").
  [[nodiscard]] std::string describe() const;
  [[nodiscard]] bool empty() const { return message.empty(); }
};

}  // namespace coba::io

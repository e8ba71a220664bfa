// Loading an instance the way every command does: parse, validate, and make
// missing bids and reserves with the cost model.
#pragma once

#include <string>
#include <vector>

#include "coba/model/json_io.hpp"
#include "coba/model/validate.hpp"

namespace coba::model {

/// Invariants: error set ⇒ the file could not be read as an instance (exit 2);
/// else problems non-empty ⇒ the instance is meaningless (also reported, never
/// solved); else `instance` is valid, with bids and reserves complete.
struct LoadResult {
  Instance instance;
  InputError error;
  std::vector<Problem> problems;
  bool bids_from_model = false;
  bool reserves_from_model = false;
  [[nodiscard]] bool ok() const { return error.message.empty() && problems.empty(); }
};

[[nodiscard]] LoadResult load_instance(const std::string& path);
/// The same from text already in memory (`source` names it in messages).
[[nodiscard]] LoadResult load_instance_text(std::string_view text, std::string_view source);

}  // namespace coba::model

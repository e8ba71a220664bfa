// Parsing JSON text with errors that name the line, shared by every JSON
// reader in coba (networks here, instances and allocations in model/).
#pragma once

#include <nlohmann/json.hpp>
#include <string_view>

#include "coba/temporal/io.hpp"

namespace coba::temporal {

/// Parses `text` into `doc`. On failure fills error.line and error.message
/// ("malformed JSON: ...") and returns false; never throws.
bool parse_json_text(std::string_view text, nlohmann::json& doc, InputError& error);

}  // namespace coba::temporal

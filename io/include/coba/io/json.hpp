// Parsing JSON text, shared by every JSON reader in coba (networks, instances,
// allocations, sim configs): errors name the line, and an object that repeats
// a key is an error naming the second key's JSON pointer (nlohmann would keep
// the last value silently, and a checker must not read a document two ways).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "coba/io/input_error.hpp"

namespace coba::io {

/// Parses `text` into `doc`. On failure fills error.line (syntax) or
/// error.path (a repeated key) and error.message ("malformed JSON: ...") and
/// returns false; never throws.
bool parse_json(std::string_view text, nlohmann::json& doc, InputError& error);

/// `key` escaped as one JSON-pointer token (RFC 6901: ~ → ~0, / → ~1).
[[nodiscard]] std::string pointer_token(std::string_view key);

}  // namespace coba::io

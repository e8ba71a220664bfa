// A study's rows in a fixed binary layout, for passing a shard between
// processes (shard_to_packed, parse_packed_shard): the fields the JSON row
// has (shard.cpp), without its text formatting and parsing. Little-endian
// whatever the machine, so mixed clusters agree.
//
// Per row: the strings instance, method, detail, run.reason,
// run.explanation (each a u32 length and its bytes); u64 seed; u8 outcome,
// u8 run.end (their enum values); u8 flags (tie, rescued, run.proven,
// run.uses_indirect, then which of optimum, lower_bound, gap, gap_at_most
// follow); those optional f64s; f64 run.cost, run.lower_bound,
// run.seconds. Rows are preceded by their u64 count.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coba/study/study.hpp"

namespace coba::study::detail {

[[nodiscard]] std::string pack_rows(const std::vector<StudyRow>& rows);

/// The rows of `bytes` (all of it); nullopt with the reason in `error` for
/// anything else: truncated, an enum value out of range, bytes left over.
[[nodiscard]] std::optional<std::vector<StudyRow>> unpack_rows(std::string_view bytes, std::string& error);

}  // namespace coba::study::detail

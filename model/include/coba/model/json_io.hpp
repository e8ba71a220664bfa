// The JSON instance and allocation formats (docs/instance-format.md,
// docs/allocation-format.md; schemas under data/schema/).
//
// Reading checks the *shape* of a document (JSON syntax, member names and
// types); an error names the source, the line (for syntax) or the JSON
// pointer, and what was expected. Whether a well-formed instance *means*
// something (dangling ids, cycles, ...) is validate()'s question: the two
// kinds of error are never conflated.
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>

#include "coba/model/allocation.hpp"
#include "coba/model/instance.hpp"
#include "coba/model/validate.hpp"
#include "coba/temporal/io.hpp"

namespace coba::model {

using temporal::InputError;

/// Invariant: error.message empty ⇔ instance was read. `bids_from_model` /
/// `reserves_from_model`: the file gave no bid table / reserve list, and the
/// cost model (cost_model.hpp) made them with `cost_model` options.
struct InstanceRead {
  Instance instance;
  /// Meaning problems the reader saw but the types cannot hold (an
  /// acquaintance naming an unknown robot); load_instance() reports them with
  /// validate()'s.
  std::vector<Problem> problems;
  bool bids_from_model = false;
  bool reserves_from_model = false;
  CostModelOptions cost_model;
  InputError error;
  [[nodiscard]] bool ok() const { return error.message.empty(); }
};

struct AllocationRead {
  Allocation allocation;
  InputError error;
  [[nodiscard]] bool ok() const { return error.message.empty(); }
};

/// Parses an instance document. Missing bids / reserves are left empty and
/// flagged; load_instance() (load.hpp) fills them from the cost model once
/// the instance validates.
[[nodiscard]] InstanceRead parse_instance(std::string_view text, std::string_view source);
[[nodiscard]] AllocationRead parse_allocation(std::string_view text, std::string_view source);

/// Reads and parses a file (a missing or unreadable file is an InputError).
[[nodiscard]] InstanceRead read_instance_file(const std::string& path);
[[nodiscard]] AllocationRead read_allocation_file(const std::string& path);

/// The documents, in the formats read above (round-trip exact: numbers are
/// written with enough digits to read back the same doubles).
void write_instance(std::ostream& out, const Instance& instance);
void write_allocation(std::ostream& out, const Allocation& allocation);

}  // namespace coba::model

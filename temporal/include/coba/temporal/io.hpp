// Reading and writing networks: GQR's text format and a JSON form.
//
// GQR format (one or more networks per file):
//   <max index> #<name>          header; variables are 0..max index
//   points <i> <j> ...           (coba extension, optional, before any constraint)
//   <i> <j> ( <rel> <rel> ... )  a constraint; unlisted pairs are universal
//   .                            ends the network
// JSON form: docs/temporal-formats.md.
#pragma once

#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "coba/io/input_error.hpp"
#include "coba/temporal/network.hpp"

namespace coba::temporal {

/// Where and why input could not be read (coba/io/input_error.hpp).
using InputError = io::InputError;

/// Networks read from one source, or the first error. Invariant: error.message
/// empty ⇔ success.
struct ReadResult {
  std::vector<Network> networks;
  InputError error;
  [[nodiscard]] bool ok() const { return error.message.empty(); }
};

/// The same as constraint lists (network.hpp): what a command reads when it
/// takes the networks one at a time. Invariant as ReadResult's.
struct ListReadResult {
  std::vector<ConstraintList> networks;
  InputError error;
  [[nodiscard]] bool ok() const { return error.message.empty(); }
};

/// Largest network accepted from a file: its dense form holds n² relations.
inline constexpr int kMaxVariables = 20000;

[[nodiscard]] ListReadResult read_gqr_lists(std::istream& in, std::string_view source);
[[nodiscard]] ListReadResult read_json_lists(std::istream& in, std::string_view source);
/// Reads a file, choosing the format by content: JSON when the first
/// non-blank character is '{' or '['.
[[nodiscard]] ListReadResult read_network_file_lists(const std::string& path);

/// The same, each network made dense.
[[nodiscard]] ReadResult read_gqr(std::istream& in, std::string_view source);
[[nodiscard]] ReadResult read_json(std::istream& in, std::string_view source);
[[nodiscard]] ReadResult read_network_file(const std::string& path);

void write_gqr(std::ostream& out, const Network& net);
void write_json(std::ostream& out, const std::vector<Network>& nets);

}  // namespace coba::temporal

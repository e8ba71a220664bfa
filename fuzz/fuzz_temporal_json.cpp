// Fuzz target: the JSON network reader (temporal/io.hpp read_json). Oracles:
// what write_json() writes reads back the same networks; small networks are
// solved and the proof of the answer is accepted by the proof checker.
#include <nlohmann/json.hpp>
#include <sstream>

#include "network_checks.hpp"

namespace {

using namespace coba;
using nlohmann::json;

std::uint64_t network_cells(const json& net) {
  if (!net.is_object()) return 0;
  const auto it = net.find("variables");
  if (it == net.end() || !it->is_number_integer()) return 0;
  const long long n = it->get<long long>();
  if (n < 1 || n > temporal::kMaxVariables) return 0;
  return static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(n);
}

/// Relation cells read_json would allocate (its document layouts mirrored).
/// Unparsable text allocates none; a parse that throws something else than a
/// parse error is left for read_json to meet.
std::uint64_t cells(std::string_view text) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error&) {
    return 0;
  } catch (const json::exception&) {
    return 0;
  }
  std::uint64_t total = 0;
  const json* nets = &doc;
  if (doc.is_object() && doc.contains("networks")) nets = &doc["networks"];
  if (nets->is_array()) {
    for (const json& n : *nets) total += network_cells(n);
  } else {
    total += network_cells(*nets);
  }
  return total;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > fuzz::kMaxInput) return 0;
  const std::string_view text = fuzz::text_of(data, size);
  if (cells(text) > fuzz::kMaxCells) return 0;
  std::istringstream in{std::string(text)};
  const temporal::ReadResult read = temporal::read_json(in, "fuzz");
  if (!read.ok()) {
    if (!read.networks.empty()) fuzz::fail("a read error with networks: " + read.error.describe());
    return 0;
  }
  if (read.networks.empty()) fuzz::fail("read_json: no network and no error");
  std::ostringstream out;
  temporal::write_json(out, read.networks);
  std::istringstream back(out.str());
  const temporal::ReadResult again = temporal::read_json(back, "written");
  if (!again.ok()) fuzz::fail("written networks do not read: " + again.error.describe() + "\n" + out.str());
  fuzz::expect_same_networks(read.networks, again.networks, out.str());
  for (const temporal::Network& net : read.networks) fuzz::solve_and_check(net);
  return 0;
}

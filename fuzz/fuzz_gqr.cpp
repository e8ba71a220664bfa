// Fuzz target: the GQR network reader (temporal/io.hpp read_gqr). Oracles:
// what write_gqr() writes reads back the same networks; small networks are
// solved and the proof of the answer is accepted by the proof checker.
#include <sstream>

#include "network_checks.hpp"

namespace {

using namespace coba;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// Relation cells read_gqr would allocate: (n)² per header, again per
/// `points` line (a guard mirroring the reader's tokens; over-counts are harmless).
std::uint64_t cells(std::string_view text) {
  std::uint64_t total = 0, n = 0;
  bool open = false;
  while (!text.empty()) {
    const std::size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view() : text.substr(eol + 1);
    while (!line.empty() && is_blank(line.front())) line.remove_prefix(1);
    std::size_t end = 0;
    while (end < line.size() && !is_blank(line[end])) ++end;
    const std::string_view first = line.substr(0, end);
    if (first.empty() || first.front() == '%') continue;
    if (!open) {
      // A header; anything but a count the reader accepts ends the reading.
      std::uint64_t v = 0;
      for (const char c : first) {
        if (c < '0' || c > '9' || v >= static_cast<std::uint64_t>(temporal::kMaxVariables)) return total;
        v = v * 10 + static_cast<std::uint64_t>(c - '0');
      }
      if (v >= static_cast<std::uint64_t>(temporal::kMaxVariables)) return total;
      n = v + 1;
      total += n * n;
      open = true;
    } else if (first == ".") {
      open = false;
    } else if (first == "points") {
      total += n * n;
    }
  }
  return total;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > fuzz::kMaxInput) return 0;
  const std::string_view text = fuzz::text_of(data, size);
  if (cells(text) > fuzz::kMaxCells) return 0;
  std::istringstream in{std::string(text)};
  const temporal::ReadResult read = temporal::read_gqr(in, "fuzz");
  if (!read.ok()) {
    if (!read.networks.empty()) fuzz::fail("a read error with networks: " + read.error.describe());
    if (read.error.line < 0) fuzz::fail("a negative line: " + read.error.describe());
    return 0;
  }
  if (read.networks.empty()) fuzz::fail("read_gqr: no network and no error");
  std::ostringstream out;
  for (const temporal::Network& net : read.networks) temporal::write_gqr(out, net);
  std::istringstream back(out.str());
  const temporal::ReadResult again = temporal::read_gqr(back, "written");
  if (!again.ok()) fuzz::fail("written networks do not read: " + again.error.describe() + "\n" + out.str());
  fuzz::expect_same_networks(read.networks, again.networks, out.str());
  for (const temporal::Network& net : read.networks) fuzz::solve_and_check(net);
  return 0;
}

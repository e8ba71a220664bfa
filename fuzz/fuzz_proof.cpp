// Fuzz target: the independent proof checker (proofs/qcn_checker.hpp
// check_proof_stream). Oracles: the report's invariants — an unreadable
// stream says why, a valid proof has no error, an invalid one has one.
#include <sstream>

#include "coba/proofs/qcn_checker.hpp"
#include "fuzz_common.hpp"

namespace {

using namespace coba;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Cells the checker allocates: vars² per proof (a guard mirroring its tokens).
std::uint64_t cells(std::string_view text) {
  std::uint64_t total = 0;
  while (!text.empty()) {
    const std::size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text = eol == std::string_view::npos ? std::string_view() : text.substr(eol + 1);
    while (!line.empty() && is_blank(line.front())) line.remove_prefix(1);
    if (line.substr(0, 4) != "vars") continue;
    line.remove_prefix(4);
    while (!line.empty() && is_blank(line.front())) line.remove_prefix(1);
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < line.size() && line[k] >= '0' && line[k] <= '9' && v <= proofs::kMaxVars; ++k) {
      v = v * 10 + static_cast<std::uint64_t>(line[k] - '0');
    }
    if (v <= proofs::kMaxVars) total += v * v;
  }
  return total;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > fuzz::kMaxInput) return 0;
  const std::string_view text = fuzz::text_of(data, size);
  if (cells(text) > fuzz::kMaxCells) return 0;
  std::istringstream in{std::string(text)};
  const proofs::CheckReport report = proofs::check_proof_stream(in, "fuzz");
  if (!report.readable && report.error.empty()) fuzz::fail("unreadable without an error");
  if (report.readable && !report.error.empty()) fuzz::fail("readable with an error: " + report.error);
  for (const proofs::ProofVerdict& v : report.proofs) {
    if (v.valid != v.error.empty()) fuzz::fail("a verdict whose validity and error disagree: " + v.error);
    if (v.claim != "sat" && v.claim != "unsat") fuzz::fail("a verdict with the claim \"" + v.claim + "\"");
  }
  if (report.all_valid() && report.proofs.empty()) fuzz::fail("all_valid() with no proof");
  return 0;
}

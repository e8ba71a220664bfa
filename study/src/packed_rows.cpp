#include "packed_rows.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>

namespace coba::study::detail {
namespace {

constexpr int kOutcomeCount = static_cast<int>(Outcome::OutOfMemory) + 1;
constexpr int kRunEndCount = static_cast<int>(RunEnd::OutOfMemory) + 1;

enum Flag : unsigned {
  kTie = 1U << 0,
  kRescued = 1U << 1,
  kProven = 1U << 2,
  kUsesIndirect = 1U << 3,
  kOptimum = 1U << 4,
  kLowerBound = 1U << 5,
  kGap = 1U << 6,
  kGapAtMost = 1U << 7,
};

class Writer {
 public:
  void u8(unsigned v) { out_.push_back(static_cast<char>(v & 0xFFU)); }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) u8(v >> (8 * k));
  }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) u8(static_cast<unsigned>(v >> (8 * k)));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void text(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_ += s;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

/// Reads `bytes` front to back; once something is missing every read gives 0
/// and ok() is false, so a decoder checks once per row.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : in_(bytes) {}
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] bool done() const { return in_.empty(); }
  unsigned u8() { return has(1) ? static_cast<unsigned char>(take(1)[0]) : 0U; }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(u8()) << (8 * k);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>(u8()) << (8 * k);
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  std::string text() {
    const std::uint32_t n = u32();
    return has(n) ? std::string(take(n)) : std::string();
  }

 private:
  bool has(std::size_t n) {
    ok_ = ok_ && in_.size() >= n;
    return ok_;
  }
  std::string_view take(std::size_t n) {
    const std::string_view head = in_.substr(0, n);
    in_.remove_prefix(n);
    return head;
  }
  std::string_view in_;
  bool ok_ = true;
};

}  // namespace

std::string pack_rows(const std::vector<StudyRow>& rows) {
  Writer w;
  w.u64(rows.size());
  for (const StudyRow& r : rows) {
    w.text(r.instance);
    w.text(r.method);
    w.text(r.detail);
    w.text(r.run.reason);
    w.text(r.run.explanation);
    w.u64(r.seed);
    w.u8(static_cast<unsigned>(r.outcome));
    w.u8(static_cast<unsigned>(r.run.end));
    unsigned flags = 0;
    flags |= r.tie ? kTie : 0U;
    flags |= r.rescued ? kRescued : 0U;
    flags |= r.run.proven ? kProven : 0U;
    flags |= r.run.uses_indirect ? kUsesIndirect : 0U;
    flags |= r.optimum ? kOptimum : 0U;
    flags |= r.lower_bound ? kLowerBound : 0U;
    flags |= r.gap ? kGap : 0U;
    flags |= r.gap_at_most ? kGapAtMost : 0U;
    w.u8(flags);
    for (const std::optional<double>& v : {r.optimum, r.lower_bound, r.gap, r.gap_at_most}) {
      if (v) w.f64(*v);
    }
    w.f64(r.run.cost);
    w.f64(r.run.lower_bound);
    w.f64(r.run.seconds);
  }
  return w.take();
}

std::optional<std::vector<StudyRow>> unpack_rows(std::string_view bytes, std::string& error) {
  Reader in(bytes);
  const std::uint64_t count = in.u64();
  // Each row takes at least 51 bytes: a count beyond that is no count.
  if (!in.ok() || count > bytes.size() / 51) {
    error = "the row count is missing or larger than the rows";
    return std::nullopt;
  }
  std::vector<StudyRow> rows(count);
  for (std::uint64_t k = 0; k < count; ++k) {
    StudyRow& r = rows[k];
    r.instance = in.text();
    r.method = in.text();
    r.detail = in.text();
    r.run.reason = in.text();
    r.run.explanation = in.text();
    r.seed = in.u64();
    const unsigned outcome = in.u8(), end = in.u8(), flags = in.u8();
    if (outcome >= static_cast<unsigned>(kOutcomeCount) || end >= static_cast<unsigned>(kRunEndCount)) {
      error = fmt::format("row {}: outcome {} or run end {} is out of range", k, outcome, end);
      return std::nullopt;
    }
    r.outcome = static_cast<Outcome>(outcome);
    r.run.end = static_cast<RunEnd>(end);
    r.tie = (flags & kTie) != 0;
    r.rescued = (flags & kRescued) != 0;
    r.run.proven = (flags & kProven) != 0;
    r.run.uses_indirect = (flags & kUsesIndirect) != 0;
    if ((flags & kOptimum) != 0) r.optimum = in.f64();
    if ((flags & kLowerBound) != 0) r.lower_bound = in.f64();
    if ((flags & kGap) != 0) r.gap = in.f64();
    if ((flags & kGapAtMost) != 0) r.gap_at_most = in.f64();
    r.run.cost = in.f64();
    r.run.lower_bound = in.f64();
    r.run.seconds = in.f64();
    if (!in.ok()) {
      error = fmt::format("row {} of {} is truncated", k, count);
      return std::nullopt;
    }
  }
  if (!in.done()) {
    error = "bytes are left after the last row";
    return std::nullopt;
  }
  return rows;
}

}  // namespace coba::study::detail

// Deadlines from limits in seconds. Every seconds limit that becomes a point
// on the steady clock goes through Deadline::after(): `now + seconds` in the
// clock's 64-bit nanoseconds overflows past ~9.2e9 s (292 years) and a
// duration_cast of NaN or ±∞ is undefined, so the conversion saturates
// instead. A limit that leaves no deadline: 0 (the "none" of every options
// struct), +∞, anything past the clock's range; and, so that a bad value can
// never mean "stop at once", NaN and negative limits too (callers that can
// report a status reject those before they get here).
//
// A deadline may also watch a stop flag (or_when): once the flag is set it has
// passed, whatever the clock says, so a caller's interrupt (Ctrl-C in Python)
// ends every search that checks its deadline, through the same checks.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

namespace coba::temporal {

/// A point in time at which a search gives up, or none (the default).
class Deadline {
 public:
  using Clock = std::chrono::steady_clock;

  Deadline() = default;

  /// `seconds` after `start`; none unless 0 < seconds and start + seconds is
  /// on the clock.
  [[nodiscard]] static Deadline after(double seconds, Clock::time_point start = Clock::now()) {
    Deadline d;
    if (!(seconds > 0.0) || !std::isfinite(seconds)) return d;
    // In the clock's ticks, as a double: compared before any conversion.
    const double ticks = std::chrono::duration<double, Clock::period>(std::chrono::duration<double>(seconds)).count();
    const double room = static_cast<double>(Clock::time_point::max().time_since_epoch().count()) -
                        static_cast<double>(start.time_since_epoch().count());
    // Half the room: a double within rounding of the room could still cast
    // past it; a deadline 146 years out is as good as none.
    if (!(ticks < room / 2.0)) return d;
    d.at_ = start + Clock::duration(static_cast<Clock::rep>(ticks));
    return d;
  }

  /// The same point in time, also passed once `*stop` is true. The flag must
  /// outlive every copy of the deadline; nullptr: no flag.
  [[nodiscard]] Deadline or_when(const std::atomic<bool>* stop) const {
    Deadline d = *this;
    d.stop_ = stop;
    return d;
  }

  /// No point in time (a stop flag may still end the search).
  [[nodiscard]] bool none() const { return at_ == Clock::time_point::max(); }
  /// Neither a point in time nor a stop flag: passed() is always false.
  [[nodiscard]] bool never() const { return none() && stop_ == nullptr; }
  [[nodiscard]] bool stopped() const { return stop_ != nullptr && stop_->load(std::memory_order_relaxed); }
  [[nodiscard]] bool passed(Clock::time_point now = Clock::now()) const { return stopped() || (!none() && now >= at_); }
  /// Seconds until the point in time: +∞ if none, 0 once passed or stopped.
  [[nodiscard]] double seconds_left(Clock::time_point now = Clock::now()) const {
    if (stopped()) return 0.0;
    if (none()) return std::numeric_limits<double>::infinity();
    return now >= at_ ? 0.0 : std::chrono::duration<double>(at_ - now).count();
  }
  /// time_point::max() if none.
  [[nodiscard]] Clock::time_point at() const { return at_; }

  /// The earlier of two deadlines (watching the stop flag of either).
  [[nodiscard]] static Deadline earlier(Deadline a, Deadline b) {
    Deadline d = a.at_ <= b.at_ ? a : b;
    if (d.stop_ == nullptr) d.stop_ = a.stop_ != nullptr ? a.stop_ : b.stop_;
    return d;
  }

 private:
  Clock::time_point at_ = Clock::time_point::max();
  const std::atomic<bool>* stop_ = nullptr;
};

}  // namespace coba::temporal

#pragma once
// Discrete-event scheduler. Events run in the total order (time, priority, insertion sequence):
// earlier time first; at equal time lower priority value first; then first scheduled first.
// An event is 40 bytes and stored by value in a binary heap: scheduling allocates only when the
// heap's vector grows. No global simulator: each world owns its scheduler. Nothing is cancelled:
// a device that no longer wants an event it scheduled ignores it when it comes (the host's timeouts carry a token).
#include "dqlcs/core/sim_time.hpp"

#include <cstdint>
#include <vector>

namespace dqlcs {

/// Identifies a scheduled event; equal to its insertion sequence number.
struct EventId {
  std::uint64_t seq = 0;
  constexpr auto operator<=>(const EventId&) const = default;
};

/// Receives events. `kind` and `arg` are the handler's own codes, passed back unchanged.
class EventHandler {
public:
  virtual void on_event(std::uint32_t kind, std::uint64_t arg) = 0;

protected:
  ~EventHandler() = default;
};

/// Event priorities: lower runs first among events at the same time.
enum class Priority : std::int32_t {
  interrupt = -10, ///< e.g. the E-stop interrupt of §5.1.4
  normal = 0,
};

class Scheduler {
public:
  [[nodiscard]] SimTime now() const { return now_; }

  /// Schedules `handler.on_event(kind, arg)` at absolute time `at` (never before now()).
  EventId schedule_at(SimTime at, EventHandler& handler, std::uint32_t kind, std::uint64_t arg = 0,
                      Priority priority = Priority::normal);
  /// Schedules after `delay` (>= 0) from now().
  EventId schedule_in(SimTime delay, EventHandler& handler, std::uint32_t kind, std::uint64_t arg = 0,
                      Priority priority = Priority::normal) {
    return schedule_at(now_ + delay, handler, kind, arg, priority);
  }
  /// Runs the next event; false when none is pending.
  bool step();
  /// Runs every event with time <= `until`, then sets now() to `until` (if later than now()).
  void run_until(SimTime until);
  /// Runs until no event is pending or `stop()` is called from a handler.
  void run();
  /// Makes `run()` / `run_until()` return after the current event.
  void stop() { stop_requested_ = true; }

  [[nodiscard]] std::size_t pending() const { return heap_.size(); }
  [[nodiscard]] std::uint64_t executed() const { return executed_; }
  /// Drops every pending event and rewinds time to zero (sequence numbers keep counting).
  void reset();

private:
  struct Event {
    std::int64_t time_ns;
    std::int32_t priority;
    std::uint32_t kind;
    std::uint64_t seq;
    EventHandler* handler;
    std::uint64_t arg;
  };
  static bool later(const Event& a, const Event& b) {
    if (a.time_ns != b.time_ns) return a.time_ns > b.time_ns;
    if (a.priority != b.priority) return a.priority > b.priority;
    return a.seq > b.seq;
  }
  Event pop_top();

  std::vector<Event> heap_;
  SimTime now_{};
  std::uint64_t next_seq_ = 0;
  std::uint64_t executed_ = 0;
  bool stop_requested_ = false;
};

} // namespace dqlcs

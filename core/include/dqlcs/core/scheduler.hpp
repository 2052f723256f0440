#pragma once
// Discrete-event scheduler. Events run in the total order (time, priority, insertion sequence):
// earlier time first; at equal time lower priority value first; then first scheduled first.
// The pending events are 16-byte keys (time; then priority, sequence and payload slot fused into
// one word) in two places: the near run, a short queue in key order that grows only at its end
// (most events are scheduled after all the pending ones that matter: a modem's characters queue
// up behind each other), and a 4-ary heap for the rest, which takes the run's last key when a new
// key belongs just before it. The next event is the earlier of the two fronts, so the order is
// the keys' own, wherever they wait. Handler, kind and argument wait out of line in a slot table
// that is reused. Scheduling allocates only when the heap or the table grows. No global
// simulator: each world owns its scheduler. Nothing is cancelled: a device that no longer wants
// an event it scheduled ignores it when it comes (the host's timeouts carry a token, the E-stop a
// generation).
#include "dqlcs/core/sim_time.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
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

/// Event priorities: lower runs first among events at the same time (-8..7).
enum class Priority : std::int8_t {
  interrupt = -4, ///< e.g. the E-stop interrupt of §5.1.4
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

  [[nodiscard]] std::size_t pending() const { return heap_.size() - kPad + (run_end_ - run_begin_); }
  [[nodiscard]] std::uint64_t executed() const { return executed_; }
  /// Drops every pending event and rewinds time to zero (sequence numbers keep counting).
  void reset();

private:
  /// What the heap orders: 16 bytes. `order` holds, from the top, the priority biased to
  /// unsigned (4 bits), the insertion sequence (36 bits) and the payload slot (24 bits): one
  /// comparison settles priority and sequence, and the slot (unique with them) never decides.
  struct Key {
    std::int64_t time_ns;
    std::uint64_t order;
    [[nodiscard]] std::uint32_t slot() const { return static_cast<std::uint32_t>(order & kSlotMask); }
  };
  struct Payload {
    EventHandler* handler;
    std::uint64_t arg;
    std::uint32_t kind;
    std::uint32_t next_free; ///< while the slot is free: the next free slot (kNoSlot: none)
  };
  /// Allocates on 64-byte boundaries, so that with kPad leading keys the four children of a
  /// node share one cache line.
  template <class T>
  struct LineAligned {
    using value_type = T;
    LineAligned() = default;
    template <class U>
    explicit LineAligned(const LineAligned<U>&) {}
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{64})); }
    void deallocate(T* p, std::size_t) { ::operator delete (p, std::align_val_t{64}); }
    friend bool operator==(const LineAligned&, const LineAligned&) { return true; }
  };
  static constexpr std::size_t kPad = 3;
  static constexpr std::uint32_t kNoSlot = 0xFFFFFFFF;
  static constexpr int kSlotBits = 24;
  static constexpr int kSeqBits = 36;
  static constexpr std::uint64_t kSlotMask = (std::uint64_t{1} << kSlotBits) - 1;
  static constexpr std::size_t kArity = 4;
  static constexpr std::uint32_t kRunCapacity = 32; ///< keys the near run holds
  static_assert((kRunCapacity & (kRunCapacity - 1)) == 0, "positions count on past the capacity: a power of two");
  static bool before(const Key& a, const Key& b) {
    return a.time_ns < b.time_ns || (a.time_ns == b.time_ns && a.order < b.order);
  }
  static EventId id_of(const Key& k) { return EventId{(k.order >> kSlotBits) & ((std::uint64_t{1} << kSeqBits) - 1)}; }
  /// Places `k` at the end of the near run, or in the heap.
  EventId place(Key k);
  /// place() for a key that belongs before the run's last key.
  EventId place_before_run_end(Key k);
  void heap_push(Key k);
  EventId heap_insert(Key k);
  /// schedule_at() when no slot is free: the table grows by one.
  EventId schedule_in_new_slot(SimTime at, EventHandler& handler, std::uint32_t kind, std::uint64_t arg,
                               Priority priority);
  void sift_up(std::size_t i, Key k);
  void pop_heap_front();
  /// The earliest pending key, from the run or the heap; false when none is pending.
  bool next_key(Key& k, bool& from_run) const;
  void run_front(const Key& top, bool from_run);

  std::vector<Key, LineAligned<Key>> heap_ = std::vector<Key, LineAligned<Key>>(kPad); ///< root at kPad
  /// The near run, a ring: positions run_begin_ .. run_end_ - 1 (counting on past the capacity,
  /// each at run_at(position)) hold its keys in key order.
  std::array<Key, kRunCapacity> run_{};
  std::uint32_t run_begin_ = 0, run_end_ = 0;
  Key& run_at(std::uint32_t position) { return run_[position % kRunCapacity]; }
  std::vector<Payload> slots_;
  std::uint32_t free_ = kNoSlot; ///< first free slot
  SimTime now_{};
  std::uint64_t next_seq_ = 0;
  std::uint64_t executed_ = 0;
  bool stop_requested_ = false;
};

} // namespace dqlcs

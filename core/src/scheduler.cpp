#include "dqlcs/core/scheduler.hpp"

#include <cassert>

namespace dqlcs {

// Heap positions below are logical (root 0); heap_[kPad + i] holds position i, so the children
// 4i+1..4i+4 of position i sit at heap_[4(i+1)..4(i+1)+3], one aligned cache line.

// Hole-based: the key moves once, the others step aside.
[[gnu::always_inline]] inline void Scheduler::sift_up(std::size_t i, Key k) {
  Key* h = heap_.data() + kPad;
  while (i > 0) {
    const std::size_t parent = (i - 1) / kArity;
    if (!before(k, h[parent])) break;
    h[i] = h[parent];
    i = parent;
  }
  h[i] = k;
}

// Removes the front: the hole walks down to a leaf along the earliest children, and the last key
// fills it from there (few comparisons: the last key almost always belongs near the bottom).
[[gnu::always_inline]] inline void Scheduler::pop_heap_front() {
  const Key last = heap_.back();
  heap_.pop_back();
  const std::size_t n = heap_.size() - kPad;
  if (n == 0) return;
  Key* h = heap_.data() + kPad;
  std::size_t i = 0;
  for (;;) {
    const std::size_t first = i * kArity + 1;
    if (first >= n) break;
    std::size_t best = first;
    const std::size_t end = first + kArity < n ? first + kArity : n;
    for (std::size_t c = first + 1; c < end; ++c)
      if (before(h[c], h[best])) best = c;
    __builtin_prefetch(h + best * kArity + 1); // the next level's line, while this one moves
    h[i] = h[best];
    i = best;
  }
  sift_up(i, last);
}

[[gnu::always_inline]] inline void Scheduler::heap_push(Key k) {
  heap_.emplace_back();
  sift_up(heap_.size() - 1 - kPad, k);
}

// The run only grows at its end. A key that belongs before its last key, but not before the one
// ahead of that, sends the last key to the heap and takes its place: the last key is mostly an
// event far ahead, such as an E-stop contact no longer wanted, that every later key would
// otherwise have to pass. A key that belongs farther in, or a full run, leaves the key to the
// heap. The slow paths are calls schedule_at ends with (tail calls): it keeps nothing across them
// and saves hardly a register.
[[gnu::always_inline]] inline EventId Scheduler::place(Key k) {
  const std::uint32_t n = run_end_ - run_begin_;
  if (n != 0 && before(k, run_at(run_end_ - 1))) return place_before_run_end(k);
  if (n == kRunCapacity) return heap_insert(k);
  run_at(run_end_++) = k;
  return id_of(k);
}

[[gnu::noinline]] EventId Scheduler::place_before_run_end(Key k) {
  Key& last = run_at(run_end_ - 1);
  if (run_end_ - run_begin_ >= 2 && before(k, run_at(run_end_ - 2))) return heap_insert(k);
  heap_push(last);
  last = k;
  return id_of(k);
}

[[gnu::noinline]] EventId Scheduler::heap_insert(Key k) {
  heap_push(k);
  return id_of(k);
}

[[gnu::noinline]] EventId Scheduler::schedule_in_new_slot(SimTime at, EventHandler& handler, std::uint32_t kind,
                                                          std::uint64_t arg, Priority priority) {
  const auto slot = static_cast<std::uint32_t>(slots_.size());
  assert(slot <= kSlotMask && "at most 2^24 events pending");
  slots_.push_back(Payload{nullptr, 0, 0, kNoSlot});
  free_ = slot;
  return schedule_at(at, handler, kind, arg, priority);
}

EventId Scheduler::schedule_at(SimTime at, EventHandler& handler, std::uint32_t kind, std::uint64_t arg,
                               Priority priority) {
  assert(at >= now_ && "events cannot be scheduled in the past");
  assert(static_cast<int>(priority) >= -8 && static_cast<int>(priority) <= 7);
  const std::uint32_t slot = free_;
  if (slot == kNoSlot) [[unlikely]]
    return schedule_in_new_slot(at, handler, kind, arg, priority);
  const std::uint64_t seq = next_seq_++;
  assert(seq < (std::uint64_t{1} << kSeqBits) && "a scheduler runs at most 2^36 events (one trial)");
  free_ = slots_[slot].next_free;
  slots_[slot] = Payload{&handler, arg, kind, kNoSlot};
  const auto biased = static_cast<std::uint64_t>(static_cast<int>(priority) + 8);
  return place(Key{at.ns(), (biased << (kSeqBits + kSlotBits)) | (seq << kSlotBits) | slot});
}

[[gnu::always_inline]] inline bool Scheduler::next_key(Key& k, bool& from_run) const {
  const bool heap_empty = heap_.size() == kPad;
  if (run_begin_ != run_end_) {
    const Key& front = run_[run_begin_ % kRunCapacity];
    from_run = heap_empty || before(front, heap_[kPad]);
    k = from_run ? front : heap_[kPad];
    return true;
  }
  if (heap_empty) return false;
  from_run = false;
  k = heap_[kPad];
  return true;
}

// One event: the front key leaves the run or the heap, its slot is freed, the clock moves, the
// handler runs. Inlined into the run loops, so that a run saves and restores registers once, not
// every event.
[[gnu::always_inline]] inline void Scheduler::run_front(const Key& top, bool from_run) {
  __builtin_prefetch(&slots_[top.slot()]); // its payload arrives while the front is repaired
  if (from_run) {
    ++run_begin_;
  } else {
    pop_heap_front();
  }
  const std::uint32_t slot = top.slot();
  // Field by field, each load as wide as schedule_at's store of it: a payload written moments
  // ago is then forwarded from the store buffer instead of waiting for it to drain.
  Payload& p = slots_[slot];
  EventHandler* const handler = p.handler;
  const std::uint64_t arg = p.arg;
  const std::uint32_t kind = p.kind;
  p.next_free = free_;
  free_ = slot;
  now_ = SimTime::from_ns(top.time_ns);
  ++executed_;
  handler->on_event(kind, arg);
}

bool Scheduler::step() {
  Key top{};
  bool from_run = false;
  if (!next_key(top, from_run)) return false;
  run_front(top, from_run);
  return true;
}

void Scheduler::run_until(SimTime until) {
  stop_requested_ = false;
  Key top{};
  bool from_run = false;
  while (!stop_requested_) {
    if (!next_key(top, from_run) || top.time_ns > until.ns()) break;
    run_front(top, from_run);
  }
  if (!stop_requested_ && until > now_) now_ = until;
}

void Scheduler::run() {
  stop_requested_ = false;
  Key top{};
  bool from_run = false;
  while (!stop_requested_ && next_key(top, from_run)) run_front(top, from_run);
}

void Scheduler::reset() {
  heap_.resize(kPad);
  run_begin_ = run_end_ = 0;
  slots_.clear();
  free_ = kNoSlot;
  now_ = SimTime::zero();
  stop_requested_ = false;
}

} // namespace dqlcs

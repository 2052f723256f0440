#include "dqlcs/core/scheduler.hpp"

#include <cassert>

namespace dqlcs {

// Heap positions below are logical (root 0); heap_[kPad + i] holds position i, so the children
// 4i+1..4i+4 of position i sit at heap_[4(i+1)..4(i+1)+3], one aligned cache line.

EventId Scheduler::schedule_at(SimTime at, EventHandler& handler, std::uint32_t kind, std::uint64_t arg,
                               Priority priority) {
  assert(at >= now_ && "events cannot be scheduled in the past");
  const std::uint64_t seq = next_seq_++;
  assert(seq < (std::uint64_t{1} << kSeqBits) && "a scheduler runs at most 2^36 events (one trial)");
  assert(static_cast<int>(priority) >= -8 && static_cast<int>(priority) <= 7);
  std::uint32_t slot = free_;
  if (slot == kNoSlot) {
    slot = static_cast<std::uint32_t>(slots_.size());
    assert(slot <= kSlotMask && "at most 2^24 events pending");
    slots_.push_back(Payload{&handler, arg, kind, kNoSlot});
  } else {
    free_ = slots_[slot].next_free;
    slots_[slot] = Payload{&handler, arg, kind, kNoSlot};
  }
  const auto biased = static_cast<std::uint64_t>(static_cast<int>(priority) + 8);
  heap_.emplace_back();
  sift_up(heap_.size() - 1 - kPad, Key{at.ns(), (biased << (kSeqBits + kSlotBits)) | (seq << kSlotBits) | slot});
  return EventId{seq};
}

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
[[gnu::always_inline]] inline void Scheduler::pop_front() {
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

// One event: the front key leaves the heap, its slot is freed, the clock moves, the handler runs.
// Inlined into the run loops, so that a run saves and restores registers once, not every event.
[[gnu::always_inline]] inline void Scheduler::run_front() {
  const Key top = heap_[kPad];
  __builtin_prefetch(&slots_[top.slot()]); // its payload arrives while the heap is repaired
  pop_front();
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
  if (heap_.size() == kPad) return false;
  run_front();
  return true;
}

void Scheduler::run_until(SimTime until) {
  stop_requested_ = false;
  while (!stop_requested_) {
    if (heap_.size() == kPad || heap_[kPad].time_ns > until.ns()) break;
    run_front();
  }
  if (!stop_requested_ && until > now_) now_ = until;
}

void Scheduler::run() {
  stop_requested_ = false;
  while (!stop_requested_ && heap_.size() != kPad) run_front();
}

void Scheduler::reset() {
  heap_.resize(kPad);
  slots_.clear();
  free_ = kNoSlot;
  now_ = SimTime::zero();
  stop_requested_ = false;
}

} // namespace dqlcs

#include "dqlcs/core/scheduler.hpp"

#include <algorithm>
#include <cassert>

namespace dqlcs {

EventId Scheduler::schedule_at(SimTime at, EventHandler& handler, std::uint32_t kind, std::uint64_t arg,
                               Priority priority) {
  assert(at >= now_ && "events cannot be scheduled in the past");
  const std::uint64_t seq = next_seq_++;
  heap_.push_back(Event{at.ns(), static_cast<std::int32_t>(priority), kind, seq, &handler, arg});
  std::push_heap(heap_.begin(), heap_.end(), later);
  return EventId{seq};
}

Scheduler::Event Scheduler::pop_top() {
  std::pop_heap(heap_.begin(), heap_.end(), later);
  Event e = heap_.back();
  heap_.pop_back();
  return e;
}

bool Scheduler::step() {
  if (heap_.empty()) return false;
  const Event e = pop_top();
  now_ = SimTime::from_ns(e.time_ns);
  ++executed_;
  e.handler->on_event(e.kind, e.arg);
  return true;
}

void Scheduler::run_until(SimTime until) {
  stop_requested_ = false;
  while (!stop_requested_) {
    if (heap_.empty() || SimTime::from_ns(heap_.front().time_ns) > until) break;
    step();
  }
  if (!stop_requested_ && until > now_) now_ = until;
}

void Scheduler::run() {
  stop_requested_ = false;
  while (!stop_requested_ && step()) {
  }
}

void Scheduler::reset() {
  heap_.clear();
  now_ = SimTime::zero();
  stop_requested_ = false;
}

} // namespace dqlcs

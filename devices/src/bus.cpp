#include "dqlcs/devices/bus.hpp"

#include <algorithm>
#include <cmath>

namespace dqlcs::devices {

const char* access_name(BusAccess a) { return a == BusAccess::collide ? "collide" : "priority"; }

SimTime BusDef::frame_time(std::uint32_t payload_bits) const {
  const double bits = static_cast<double>(payload_bits) + frame_overhead_bits;
  return SimTime::from_ns(static_cast<std::int64_t>(std::ceil(bits * 1e9 / bit_rate_bps)));
}

BusCounters& BusCounters::operator+=(const BusCounters& o) {
  frames += o.frames;
  bytes += o.bytes;
  collisions += o.collisions;
  lost += o.lost;
  delivered += o.delivered;
  return *this;
}

Bus::Bus(Scheduler& sched, const BusDef& def, std::size_t stations, RngStream& rng, BusCounters& counters, Tracer trace)
    : sched_(sched), def_(def), rng_(rng), counters_(counters), trace_(trace), receivers_(stations, nullptr),
      queues_(stations), ready_at_(stations) {}

void Bus::send(std::size_t from, const SharedClassifier& c) {
  if (receivers_[from] == nullptr) return; // not on the bus
  queues_[from].push_back({c, 0});
  if (!busy_) schedule_contention(sched_.now());
}

void Bus::detach(std::size_t i) {
  receivers_[i] = nullptr;
  const bool on_air = std::find(on_air_.begin(), on_air_.end(), i) != on_air_.end();
  auto& q = queues_[i];
  const std::size_t keep = on_air && !q.empty() ? 1 : 0;
  counters_.lost += q.size() - keep;
  q.erase(q.begin() + static_cast<std::ptrdiff_t>(keep), q.end());
}

bool Bus::idle() const {
  return !busy_ && std::all_of(queues_.begin(), queues_.end(), [](const auto& q) { return q.empty(); });
}

void Bus::drop_all() {
  for (auto& q : queues_) {
    counters_.lost += q.size();
    q.clear();
  }
  on_air_.clear();
  busy_ = false;
}

void Bus::schedule_contention(SimTime at) { sched_.schedule_in(at - sched_.now(), *this, contend); }

void Bus::on_event(std::uint32_t kind, std::uint64_t) {
  if (kind == end_of_frame) {
    finish();
  } else if (!busy_) {
    start();
  }
}

void Bus::start() {
  const SimTime now = sched_.now();
  std::optional<SimTime> next; // the earliest a waiting station may try again
  for (std::size_t i = 0; i < queues_.size(); ++i) {
    if (queues_[i].empty()) continue;
    if (ready_at_[i] <= now) {
      on_air_.push_back(i);
      if (def_.access == BusAccess::priority) break; // the lowest-numbered waiting station wins
    } else if (!next || ready_at_[i] < *next) {
      next = ready_at_[i];
    }
  }
  if (on_air_.empty()) {
    if (next) schedule_contention(*next);
    return;
  }
  busy_ = true;
  SimTime longest{};
  for (const std::size_t s : on_air_) {
    const std::uint32_t bits = queues_[s].front().frame.payload_bits() + def_.frame_overhead_bits;
    longest = std::max(longest, def_.frame_time(queues_[s].front().frame.payload_bits()));
    ++counters_.frames;
    counters_.bytes += (bits + 7U) / 8U;
  }
  started_ = now;
  sched_.schedule_in(longest, *this, end_of_frame);
}

void Bus::finish() {
  const SimTime now = sched_.now();
  busy_ = false;
  if (on_air_.size() == 1) {
    const std::size_t s = on_air_.front();
    const SharedClassifier frame = queues_[s].front().frame;
    queues_[s].pop_front();
    const bool lost = def_.loss_probability > 0.0 && rng_.bernoulli(def_.loss_probability);
    trace_.record({.phase = Phase::bus_frame,
                   .start = started_,
                   .end = now,
                   .index = static_cast<std::uint8_t>(s),
                   .lost = lost,
                   .module = frame.module});
    if (lost) {
      ++counters_.lost;
    } else {
      ++counters_.delivered;
      for (std::size_t r = 0; r < receivers_.size(); ++r)
        if (r != s && receivers_[r] != nullptr) receivers_[r]->on_frame(s, frame);
    }
  } else { // a collision: every frame garbled; each sender backs off 0 .. 2^min(attempts, 10) - 1 slots
    ++counters_.collisions;
    trace_.span(Phase::bus_collision, started_, now);
    for (const std::size_t s : on_air_) {
      Waiting& w = queues_[s].front();
      trace_.record({.phase = Phase::bus_frame,
                     .start = started_,
                     .end = now,
                     .index = static_cast<std::uint8_t>(s),
                     .lost = true,
                     .module = w.frame.module});
      if (receivers_[s] == nullptr || ++w.attempts >= def_.max_attempts) { // left the bus, or tried too often
        queues_[s].pop_front();
        ++counters_.lost;
        continue;
      }
      const std::uint64_t slots = rng_.below(std::uint64_t{1} << std::min<std::uint32_t>(w.attempts, 10));
      ready_at_[s] = now + SimTime::from_ns(def_.slot.ns() * static_cast<std::int64_t>(slots));
    }
  }
  on_air_.clear();
  if (!idle()) {
    start();
  } else if (on_idle_) {
    on_idle_();
  }
}

} // namespace dqlcs::devices

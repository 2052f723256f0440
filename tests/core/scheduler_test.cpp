#include "dqlcs/core/scheduler.hpp"

#include "dqlcs/core/rng.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <tuple>
#include <vector>

using namespace dqlcs;

namespace {
struct Recorder final : EventHandler {
  explicit Recorder(Scheduler& s) : sched(s) {}
  void on_event(std::uint32_t kind, std::uint64_t arg) override {
    log.push_back(kind);
    times.push_back(sched.now());
    if (arg == 1) sched.schedule_in(SimTime::from_ms(5), *this, kind + 100);
    if (arg == 2) sched.stop();
  }
  Scheduler& sched;
  std::vector<std::uint32_t> log;
  std::vector<SimTime> times;
};

/// Whether the events that ran (their ids, in the order they ran) are all the scheduled ones
/// (time, priority, id), in the order a sort of them gives.
template <class Id>
bool ran_in_key_order(std::vector<std::tuple<std::int64_t, int, Id>> scheduled, const std::vector<Id>& ran) {
  std::sort(scheduled.begin(), scheduled.end());
  if (ran.size() != scheduled.size()) return false;
  for (std::size_t i = 0; i < ran.size(); ++i)
    if (ran[i] != std::get<2>(scheduled[i])) return false;
  return true;
}
} // namespace

TEST_CASE("scheduler: events run in time order", "[core]") {
  Scheduler s;
  Recorder r(s);
  s.schedule_at(SimTime::from_ms(30), r, 3);
  s.schedule_at(SimTime::from_ms(10), r, 1);
  s.schedule_at(SimTime::from_ms(20), r, 2);
  s.run();
  CHECK(r.log == std::vector<std::uint32_t>{1, 2, 3});
  CHECK(r.times.back() == SimTime::from_ms(30));
  CHECK(s.executed() == 3);
}

TEST_CASE("scheduler: same-time events run by priority - then in insertion order", "[core]") {
  Scheduler s;
  Recorder r(s);
  const SimTime t = SimTime::from_ms(1);
  s.schedule_at(t, r, 1);
  s.schedule_at(t, r, 2);
  s.schedule_at(t, r, 3, 0, static_cast<Priority>(5)); // any value above normal runs after it
  s.schedule_at(t, r, 4, 0, Priority::interrupt);
  s.schedule_at(t, r, 5);
  s.run();
  CHECK(r.log == std::vector<std::uint32_t>{4, 1, 2, 5, 3});
}

TEST_CASE("scheduler: run_until stops at the horizon and advances the clock", "[core]") {
  Scheduler s;
  Recorder r(s);
  s.schedule_at(SimTime::from_ms(10), r, 1, 1); // reschedules itself +5 ms as kind 101
  s.schedule_at(SimTime::from_ms(40), r, 2);
  s.run_until(SimTime::from_ms(20));
  CHECK(r.log == std::vector<std::uint32_t>{1, 101});
  CHECK(s.now() == SimTime::from_ms(20));
  CHECK(s.pending() == 1);
  s.run_until(SimTime::from_ms(100));
  CHECK(r.log.back() == 2);
}

TEST_CASE("scheduler: stop() from a handler ends run() after that event", "[core]") {
  Scheduler s;
  Recorder r(s);
  s.schedule_at(SimTime::from_ms(1), r, 1, 2);
  s.schedule_at(SimTime::from_ms(2), r, 2);
  s.run();
  CHECK(r.log == std::vector<std::uint32_t>{1});
  CHECK(s.pending() == 1);
  s.reset();
  CHECK(s.pending() == 0);
  CHECK(s.now() == SimTime::zero());
}

TEST_CASE("scheduler: thousands of events with clashing times and priorities pop in (time, priority, insertion) order",
          "[core]") {
  // The heap's shape must never show: against a sort of the same events, including events
  // scheduled while others run.
  struct Logged final : EventHandler {
    explicit Logged(Scheduler& s) : sched(s), rng(5, "scheduler-test") {}
    void on_event(std::uint32_t kind, std::uint64_t) override {
      ran.push_back(kind);
      if (rng.bernoulli(0.3))
        add(sched.now() + SimTime::from_ns(1 + static_cast<std::int64_t>(rng.below(4)))); // later: a sort can say where
    }
    void add(SimTime at) {
      const auto prio = static_cast<int>(rng.below(3)) - 1;
      const auto id = static_cast<std::uint32_t>(expected.size());
      expected.push_back({at.ns(), prio, id});
      sched.schedule_at(at, *this, id, 0, static_cast<Priority>(prio));
    }
    Scheduler& sched;
    RngStream rng;
    std::vector<std::tuple<std::int64_t, int, std::uint32_t>> expected; // time, priority, insertion
    std::vector<std::uint32_t> ran;
  };
  Scheduler s;
  Logged l(s);
  for (int i = 0; i < 5000; ++i) l.add(SimTime::from_ns(static_cast<std::int64_t>(l.rng.below(50))));
  s.run();
  CHECK(ran_in_key_order(l.expected, l.ran));
  CHECK(s.pending() == 0);
}

TEST_CASE("scheduler: pending counts that swell to hundreds and ebb back to a few keep the order", "[core]") {
  // Waves of events, scheduled while others run at times that clash, grow the heap by levels and
  // shrink it back again and again: each event that runs must be the earliest (time, priority,
  // insertion) a reference set holds.
  struct Wave final : EventHandler {
    explicit Wave(Scheduler& s) : sched(s), rng(7, "scheduler-wave") {}
    void on_event(std::uint32_t, std::uint64_t id) override {
      in_order = in_order && !pending.empty() && std::get<2>(*pending.begin()) == id;
      pending.erase(pending.begin());
      const bool swelling = (sched.executed() / 400) % 2 == 0;
      const auto n = rng.below(swelling ? 4 : 2); // 1.5 or 0.5 new events an event, on average
      for (std::uint64_t i = 0; i < n; ++i)
        add(sched.now() + SimTime::from_ns(static_cast<std::int64_t>(rng.below(20))));
      most = std::max(most, sched.pending());
      if (sched.pending() > 100) high = true;
      if (high && sched.pending() < 4) {
        ++ebbs;
        high = false;
      }
    }
    void add(SimTime at) {
      const auto prio = static_cast<int>(rng.below(3)) - 1;
      pending.insert({at.ns(), prio, next_id});
      sched.schedule_at(at, *this, 0, next_id++, static_cast<Priority>(prio));
    }
    Scheduler& sched;
    RngStream rng;
    std::set<std::tuple<std::int64_t, int, std::uint64_t>> pending; // time, priority, insertion
    std::uint64_t next_id = 0;
    bool in_order = true, high = false;
    std::size_t most = 0, ebbs = 0;
  };
  Scheduler s;
  Wave w(s);
  for (int i = 0; i < 3; ++i) w.add(SimTime::from_ns(i));
  while (s.executed() < 40000 && s.step()) {
    if (s.pending() == 0) w.add(s.now()); // a wave that died out starts again
  }
  CHECK(w.in_order);
  CHECK(w.pending.size() == s.pending());
  CHECK(w.most > 200);
  CHECK(w.ebbs >= 10);
}

TEST_CASE(
    "scheduler: a stream of events queued behind each other, past far-off ones and ones that cut in, keeps the order",
    "[core]") {
  // The modem's pattern: characters queue up one behind another while a far-off event (an
  // E-stop's contact, a hold) waits, and now and then an event cuts in well ahead of the queue.
  // Streams long enough to fill the near run to its end many times over.
  struct Stream final : EventHandler {
    explicit Stream(Scheduler& s) : sched(s), rng(11, "scheduler-stream") {}
    void on_event(std::uint32_t, std::uint64_t id) override {
      ran.push_back(id);
      if (sched.executed() > 20000) return;
      const std::int64_t now = sched.now().ns();
      tail = std::max(tail, now);
      const auto n = 1 + rng.below(3);
      for (std::uint64_t i = 0; i < n; ++i)
        add(tail += 1 + static_cast<std::int64_t>(rng.below(3)));                                // behind the queue
      if (rng.bernoulli(0.05)) add(now + 1'000'000 + static_cast<std::int64_t>(rng.below(100))); // far off
      if (rng.bernoulli(0.2)) add(now + 1 + static_cast<std::int64_t>(rng.below(4)));            // cuts in
    }
    void add(std::int64_t at) {
      const auto prio = static_cast<int>(rng.below(2)) - 1;
      expected.push_back({at, prio, next_id});
      sched.schedule_at(SimTime::from_ns(at), *this, 0, next_id++, static_cast<Priority>(prio));
    }
    Scheduler& sched;
    RngStream rng;
    std::int64_t tail = 0;
    std::uint64_t next_id = 0;
    std::vector<std::tuple<std::int64_t, int, std::uint64_t>> expected; // time, priority, insertion
    std::vector<std::uint64_t> ran;
  };
  Scheduler s;
  Stream st(s);
  st.add(0);
  s.run();
  CHECK(ran_in_key_order(st.expected, st.ran));
  CHECK(s.pending() == 0);
}

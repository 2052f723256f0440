// The classic hold pattern (Vaucher & Duval 1975) in three kernels, in one process: dqlcs's
// Scheduler, a bare std::priority_queue of (time, sequence), and the SystemC 2.3 kernel (an
// sc_event_queue driving an SC_METHOD). N events stay pending; each step takes the earliest and
// schedules one more at now + uniform[0, 1 ms). Prints nanoseconds per event for each.
// Usage: dqlcs_bench_systemc N EVENTS      (tools/bench/hold-vs-systemc.sh runs it repeatedly)
#include "dqlcs/core/rng.hpp"
#include "dqlcs/core/scheduler.hpp"

#include <systemc>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <queue>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double ns_per(Clock::time_point a, Clock::time_point b, unsigned long n) {
  return std::chrono::duration<double, std::nano>(b - a).count() / static_cast<double>(n);
}

struct DqlcsHold final : dqlcs::EventHandler {
  DqlcsHold(dqlcs::Scheduler& s, unsigned long limit) : sched(s), rng(1, "hold"), left(limit) {}
  void on_event(std::uint32_t, std::uint64_t) override {
    if (--left == 0) {
      sched.stop();
      return;
    }
    sched.schedule_in(dqlcs::SimTime::from_ns(static_cast<std::int64_t>(rng.below(1'000'000))), *this, 0);
  }
  dqlcs::Scheduler& sched;
  dqlcs::RngStream rng;
  unsigned long left;
};

double dqlcs_hold(unsigned pending, unsigned long events) {
  dqlcs::Scheduler s;
  DqlcsHold h(s, events);
  for (unsigned i = 0; i < pending; ++i)
    s.schedule_in(dqlcs::SimTime::from_ns(static_cast<std::int64_t>(h.rng.below(1'000'000))), h, 0);
  const auto t0 = Clock::now();
  s.run();
  return ns_per(t0, Clock::now(), events);
}

double heap_hold(unsigned pending, unsigned long events) {
  using Item = std::pair<std::int64_t, std::uint64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  dqlcs::RngStream rng(1, "hold");
  std::uint64_t seq = 0;
  for (unsigned i = 0; i < pending; ++i) q.emplace(static_cast<std::int64_t>(rng.below(1'000'000)), seq++);
  const auto t0 = Clock::now();
  for (unsigned long k = 0; k < events; ++k) {
    const std::int64_t now = q.top().first;
    q.pop();
    q.emplace(now + static_cast<std::int64_t>(rng.below(1'000'000)), seq++);
  }
  const auto t1 = Clock::now();
  if (q.empty()) std::puts("");
  return ns_per(t0, t1, events);
}

struct SystemcHold : sc_core::sc_module {
  sc_core::sc_event_queue queue;
  dqlcs::RngStream rng{1, "hold"};
  unsigned long left;
  SC_HAS_PROCESS(SystemcHold);
  SystemcHold(sc_core::sc_module_name name, unsigned pending, unsigned long limit)
      : sc_module(name), queue("queue"), left(limit) {
    SC_METHOD(fire);
    sensitive << queue;
    dont_initialize();
    for (unsigned i = 0; i < pending; ++i)
      queue.notify(sc_core::sc_time(static_cast<double>(rng.below(1'000'000)), sc_core::SC_NS));
  }
  void fire() {
    if (--left == 0) {
      sc_core::sc_stop();
      return;
    }
    queue.notify(sc_core::sc_time(static_cast<double>(rng.below(1'000'000)), sc_core::SC_NS));
  }
};

} // namespace

int sc_main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s PENDING EVENTS\n", argv[0]);
    return 2;
  }
  const auto pending = static_cast<unsigned>(std::strtoul(argv[1], nullptr, 10));
  const unsigned long events = std::strtoul(argv[2], nullptr, 10);
  if (pending == 0 || events == 0) {
    std::fprintf(stderr, "PENDING and EVENTS must be positive\n");
    return 2;
  }
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  const double ours = dqlcs_hold(pending, events);
  const double heap = heap_hold(pending, events);
  SystemcHold h("hold", pending, events);
  const auto t0 = Clock::now();
  sc_core::sc_start();
  const double systemc = ns_per(t0, Clock::now(), events);
  std::printf("pending=%u events=%lu dqlcs_ns=%.2f heap_ns=%.2f systemc_ns=%.2f\n", pending, events, ours, heap,
              systemc);
  return 0;
}

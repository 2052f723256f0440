// Worker threads: never more than tasks.
#include "dqlcs/app/measure/threads.hpp"

#include <catch2/catch.hpp>

#include <atomic>

TEST_CASE("pool: a worker runs on no more threads than there are tasks, the caller's among them", "[tools]") {
  const auto threads = [](unsigned jobs, std::size_t tasks) {
    std::atomic<int> calls{0};
    dqlcs::app::run_on_threads(jobs, tasks, [&] { ++calls; });
    return calls.load();
  };
  CHECK(threads(8, 3) == 3);
  CHECK(threads(2, 1000) == 2);
  CHECK(threads(0, 5) == 1);
  CHECK(threads(4, 0) == 1);
}

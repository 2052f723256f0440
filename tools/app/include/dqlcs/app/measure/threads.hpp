#pragma once
// Running a worker on several threads (sweep, timing --vary): never more threads than tasks, and
// a thread the system cannot create ends in a clear error instead of std::terminate.
#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

namespace dqlcs::app {

/// Runs `worker` on min(jobs, tasks) threads, the calling thread among them, and joins them all.
/// Each call of `worker` takes tasks until none is left. When a thread cannot be started, those
/// already running finish, then a std::runtime_error says how many could be.
template <class Worker>
void run_on_threads(unsigned jobs, std::size_t tasks, Worker&& worker) {
  const std::size_t threads = std::max<std::size_t>(1, std::min<std::size_t>(jobs, tasks));
  std::vector<std::thread> pool;
  std::string failed;
  for (std::size_t t = 1; t < threads && failed.empty(); ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      failed = fmt::format("cannot start thread {} of {}: {}; give --jobs {} or fewer", t + 1, threads, e.what(), t);
    }
  }
  worker();
  for (auto& th : pool) th.join();
  if (!failed.empty()) throw std::runtime_error(failed);
}

} // namespace dqlcs::app

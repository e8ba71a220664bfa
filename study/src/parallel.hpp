// Work on items 0..count-1 in `jobs` threads, each item once; the first
// exception any item throws is rethrown once all threads have stopped (no
// item is started after it). Results go where `work` puts them (by index),
// so the order of the output never depends on the threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace coba::study::detail {

template <class Work, class Done>
void parallel_for(std::size_t count, int jobs, const Work& work, const Done& done) {
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (std::size_t k = next++; k < count; k = next++) {
      try {
        work(k);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        next = count;  // hand out no more work
        return;
      }
      const std::lock_guard lock(mutex);
      done(k);
    }
  };
  const std::size_t threads = std::min(static_cast<std::size_t>(std::max(1, jobs)), count);
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (std::size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace coba::study::detail

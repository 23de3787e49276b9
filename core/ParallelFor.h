#pragma once
// The one thread loop of navbench: runs fn(i) for i in [0, n) on `threads`
// workers that take indices in order from a shared counter. Results must not
// depend on which thread ran which index (callers write to slot i only).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace navbench {

/// Hardware threads, at least 1.
inline int hardwareThreads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

/// Runs fn(index) for every index in [0, n); fn(index, worker) when fn takes
/// two arguments (worker in [0, threads), for per-worker scratch state).
/// threads <= 0 means hardwareThreads(). The first exception thrown by fn
/// stops the hand-out of new indices and is rethrown here after all workers
/// joined.
template <typename Fn>
void parallelFor(size_t n, int threads, Fn&& fn) {
  if (threads <= 0) threads = hardwareThreads();
  threads = static_cast<int>(std::min<size_t>(static_cast<size_t>(threads), std::max<size_t>(n, 1)));
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int w) {
    for (size_t i = next++; i < n && !stop; i = next++) {
      try {
        if constexpr (std::is_invocable_v<Fn&, size_t, int>)
          fn(i, w);
        else
          fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  if (threads <= 1) {
    worker(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(static_cast<size_t>(threads));
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker, t);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace navbench

#include "core/parallel.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <vector>
#ifdef POSEBENCH_PARALLEL_STD_THREAD
#include <thread>
#endif

#include "core/cancel.h"

namespace posebench {
namespace {

// Runs item i, storing its exception; skipped once a cancellation was requested (Ctrl-C stops a
// loop within one item per thread).
void RunItem(int64_t i, const std::function<void(int64_t)>& body,
             std::vector<std::exception_ptr>& errors, std::atomic<bool>& any_error) {
  if (CancelRequested()) {
    any_error.store(true, std::memory_order_relaxed);
    errors[static_cast<size_t>(i)] = std::make_exception_ptr(Cancelled());
    return;
  }
  try {
    body(i);
  } catch (...) {
    errors[static_cast<size_t>(i)] = std::current_exception();
    any_error.store(true, std::memory_order_relaxed);
  }
}

}  // namespace

int ResolveThreads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

void ParallelFor(int64_t n, int threads, const std::function<void(int64_t)>& body) {
  if (n <= 0) return;
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  std::atomic<bool> any_error{false};
#ifdef POSEBENCH_PARALLEL_STD_THREAD
  // The ThreadSanitizer build (POSEBENCH_TSAN): GCC's libgomp is not instrumented, so TSan cannot
  // see its synchronisation and reports races that are not there. The same loop (dynamic
  // schedule, chunks of one) on std::thread, whose synchronisation TSan understands.
  const int64_t workers = std::min<int64_t>(ResolveThreads(threads), n);
  std::atomic<int64_t> next{0};
  auto work = [&] {
    for (int64_t i = next++; i < n; i = next++) RunItem(i, body, errors, any_error);
  };
  std::vector<std::thread> pool;
  for (int64_t t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
#else
#pragma omp parallel for schedule(dynamic, 1) num_threads(ResolveThreads(threads))
  for (int64_t i = 0; i < n; ++i) RunItem(i, body, errors, any_error);
#endif
  if (!any_error.load()) return;
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace posebench

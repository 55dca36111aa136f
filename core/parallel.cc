#include "core/parallel.h"

#include <omp.h>

#include <exception>
#include <vector>

namespace posebench {

int ResolveThreads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

void ParallelFor(int64_t n, int threads, const std::function<void(int64_t)>& body) {
  if (n <= 0) return;
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  bool any_error = false;
#pragma omp parallel for schedule(dynamic, 1) num_threads(ResolveThreads(threads)) \
    reduction(||                                                                   \
              : any_error)
  for (int64_t i = 0; i < n; ++i) {
    try {
      body(i);
    } catch (...) {
      errors[static_cast<size_t>(i)] = std::current_exception();
      any_error = true;
    }
  }
  if (!any_error) return;
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace posebench

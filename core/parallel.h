// Parallel loops over independent items (OpenMP). Exceptions cannot leave an OpenMP region, so
// each item's exception is caught and the one of the lowest index is rethrown after the loop:
// the error a user sees does not depend on the thread count or on timing. Each item first polls
// the cancellation flag (core/cancel.h): after Ctrl-C the remaining items are skipped and the
// loop throws Cancelled.
#pragma once

#include <cstdint>
#include <functional>

namespace posebench {

// Runs body(i) for i in [0, n) on `threads` threads (0: OpenMP's default), dynamic schedule.
void ParallelFor(int64_t n, int threads, const std::function<void(int64_t)>& body);

// The most threads a user may ask for (--threads, threads=): far beyond any machine, and below the
// point where starting the threads fails (100000 OpenMP threads crashed in libgomp).
constexpr int kMaxThreads = 4096;

// The number of threads ParallelFor(…, threads, …) uses.
int ResolveThreads(int threads);

}  // namespace posebench

// Cancellation on Ctrl-C: SIGINT or SIGTERM sets a flag (the handler does nothing else: one
// atomic store, async-signal-safe); long loops poll it and throw `Cancelled`, which unwinds
// through the atomic writers (core/atomic_file.h) so that their temporaries are removed, and
// main() turns it into exit code 130. ParallelFor (core/parallel.h) and Progress::Add
// (core/progress.h) poll it, so every loop that reports progress or runs in parallel stops
// within one item.
#pragma once

#include <stdexcept>

namespace posebench {

// Thrown by ThrowIfCancelled once a cancellation was requested. Not an InputError: main() maps
// it to 130 (128 + SIGINT, what a shell reports for a program stopped by Ctrl-C).
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("interrupted") {}
};

// Installs the SIGINT and SIGTERM handlers (once, from main). The handler is one-shot
// (SA_RESETHAND): a second Ctrl-C kills the program at once, without cleanup.
void InstallCancelHandlers();

// True once SIGINT/SIGTERM arrived (or RequestCancel was called).
bool CancelRequested();

// Throws Cancelled when a cancellation was requested; cheap (one relaxed atomic load).
void ThrowIfCancelled();

// What the signal handler does; for tests.
void RequestCancel();
void ResetCancelForTesting();

}  // namespace posebench

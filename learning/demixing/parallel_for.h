#pragma once
// Index-parallel loops for the learner. Each index's work must only write state owned by that
// index (e.g. the rows of one DOF); then the result does not depend on the number of threads.
#include <functional>

namespace crowdsynth::learn {

// Threads to use for `requested` (0: std::thread::hardware_concurrency(), at least 1).
int resolve_threads(int requested);

// Calls f(i) for i = 0 .. count-1, split into contiguous blocks over `threads` threads (the
// calling thread takes the first block). The first exception thrown by any f is rethrown after
// all threads have finished.
void parallel_for(int count, int threads, const std::function<void(int)>& f);

}  // namespace crowdsynth::learn

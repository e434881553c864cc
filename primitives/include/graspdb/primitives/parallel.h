// Work split over threads, for the stages whose items are independent
// (issue 16, item 2). graspdb's own: a loop over an atomic index on a few
// std::threads started per call (a call's items take milliseconds, a
// thread's start microseconds), so nothing outlives the call and no pool is
// shared between callers.
//
// Results stay the same whatever the thread count: fn(i) writes only item
// i's own result, and the caller combines the results in index order.
#pragma once

#include <cstddef>
#include <functional>

namespace graspdb::primitives {

// `requested` threads, or with 0 the machine's (std::thread::hardware_concurrency, at least 1).
int ResolveThreads(int requested);

// Runs fn(i) once for every i in [0, n), on up to ResolveThreads(threads)
// threads, the calling one among them, in no stated order. Returns when all
// have run. If fn throws, the items not yet started are skipped and the
// first exception is rethrown here. A thread that cannot be started leaves
// its share to the others.
void ParallelFor(int threads, std::size_t n, const std::function<void(std::size_t)>& fn);

}  // namespace graspdb::primitives

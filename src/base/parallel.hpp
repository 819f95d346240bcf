// Per-robot stages on several threads. Each index's result must depend only on its own inputs and be written
// to its own slot: then results are bit-identical whatever the thread count, since any reduction is done
// afterwards, in index order, by the caller.
#pragma once

#include <cstddef>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace tubeswarm {

#ifdef _OPENMP
inline int omp_thread() { return omp_get_thread_num(); }
inline int omp_threads() { return omp_get_num_threads(); }
#else
inline int omp_thread() { return 0; }
inline int omp_threads() { return 1; }
#endif

// Below this many items a stage runs on the calling thread: waking threads would cost more than it saves.
inline constexpr std::size_t kParallelThreshold = 2048;

// body(k) for every k in [0, n), on up to `threads` threads with a static schedule. `work` is the number of
// robots the loop covers, for the threshold, when its items are chunks of robots rather than robots.
template <class Body>
void parallel_for(int threads, std::size_t n, Body&& body, std::size_t work = 0) {
  if (threads <= 1 || (work ? work : n) < kParallelThreshold) {  // a plain loop: even a one-thread OpenMP region costs
    for (std::size_t k = 0; k < n; ++k) body(k);
    return;
  }
  const long count = static_cast<long>(n);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long k = 0; k < count; ++k) body(static_cast<std::size_t>(k));
}

// a() on the calling thread and b() on a second one, at once; without OpenMP, one after the other. a()
// stays on the calling thread so that what it works on stays in that core's caches. Neither may throw.
template <class A, class B>
void parallel_pair(A&& a, B&& b) {
#pragma omp parallel num_threads(2)
  {
    if (omp_thread() == 0) a();
    if (omp_thread() == 1 || omp_threads() == 1) b();  // a team of one (nested, or no second thread) does both
  }
}

}  // namespace tubeswarm

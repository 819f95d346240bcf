// Per-robot stages on several threads. Each index's result must depend only on its own inputs and be written
// to its own slot: then results are bit-identical whatever the thread count, since any reduction is done
// afterwards, in index order, by the caller.
#pragma once

#include <cstddef>

namespace tubeswarm {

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

}  // namespace tubeswarm

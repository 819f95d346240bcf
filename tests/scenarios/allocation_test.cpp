// The hot path does not allocate: after a warm-up, steps make no heap allocation through operator new.
// (Box2D allocates through its own pooled b2Alloc, outside this count.) Its own executable, since it
// replaces the global operator new.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "observers.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace {
std::atomic<long> allocations{0};
}

void* operator new(std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace tubeswarm {
namespace {

TEST(Allocation, StepsAfterAWarmUpAllocateNothing) {
  for (int threads : {1, 2}) {
    // 2500 robots: above the parallel threshold, with metrics rows (and the L2 error) every 10 steps.
    const Scene scene = test::scene_from(
        "tube:\n  curve:\n    - line: {from: [0, 0], to: [200, 0]}\n  radius: 40\n"
        "robots:\n  placement:\n    - grid: {origin: [2, -32], rows: 50, columns: 50, spacing: 1.3}\n"
        "controller: {h: 1}\nsimulation: {duration: 2, threads: " + std::to_string(threads) + "}\n");
    State state = initial_state(scene);
    // As a run does: contact events leave the state each step (RunFiles::drain), keeping capacity; the
    // metrics rows never enter it (they go to the observers as they are recorded).
    test::BeforeEachStep drain([](State& st) {
      st.contact_events.clear();
      return true;
    });
    run(scene, state, {&drain}, 60);  // warm-up: grids and scratch reach their size
    // What a call of the run loop allocates whatever its length (its take and observer lists): one of no step.
    long before = allocations.load();
    run(scene, state, {&drain}, 60);
    const long per_call = allocations.load() - before;
    before = allocations.load();
    run(scene, state, {&drain}, 160);
    EXPECT_EQ(state.step, 160);
    before += per_call;
    EXPECT_EQ(allocations.load() - before, 0) << "threads " << threads;
  }
}

}  // namespace
}  // namespace tubeswarm

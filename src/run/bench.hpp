// tubeswarm bench: a scene's step timed stage by stage without rendering, against Box2D stepping the same
// bodies alone with the same velocities.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "engine/scene.hpp"
#include "engine/state.hpp"
#include "run/run.hpp"

namespace tubeswarm {

struct BenchResult {
  long robots = 0;
  long steps = 0;                   // taken: fewer than asked if a stop or a fault ended the bench
  bool fault = false;
  int threads = 1;
  double setup_seconds = 0.0;       // building the state: Box2D world, projection, first metrics
  double wall_seconds = 0.0;        // the steps
  double robot_steps = 0.0;         // sum over steps of the robots in the tube
  double box2d_only_seconds = 0.0;  // the same bodies stepped by Box2D alone with the same velocities
  long peak_rss_bytes = 0;          // after the run, before the Box2D-only replay
  int exited = 0;
  long contacts_robot_robot = 0, contacts_robot_wall = 0;
  double projection = 0.0, density = 0.0, control = 0.0, filter = 0.0, physics = 0.0, contacts = 0.0, metrics = 0.0, safety = 0.0;
};

// What Box2D received at each step of a run, to step the same bodies again with no controller.
class CommandLog {
 public:
  struct Motion {  // one robot's, as Box2D keeps it, in floats
    int robot;
    float vx, vy, turn_rate;
  };
  // Call at t = 0: the bodies' headings, for the replay's world.
  void start(const State& state);
  // Call after each step: the motions the robots in the tube were given, and which of them then left.
  void record(const Scene& scene, const State& state);
  // Wall seconds of Box2D alone stepping a fresh world of the scene through the recorded steps.
  double replay(const Scene& scene) const;

 private:
  struct Entry {  // a robot entering the world at the step's end (robots.inflow, robots.recycle)
    int robot;
    Vec2 centre;
    double heading;
  };
  struct Step {
    std::vector<Motion> motions;
    std::vector<int> leaving;
    std::vector<Entry> entering;
  };
  std::vector<Step> steps_;
  std::vector<double> headings_;
  std::vector<unsigned char> entered_now_;  // record()'s scratch: the ids that entered at the step's end
};

// Runs `steps` steps of the scene (its whole duration if steps <= 0) through the run loop, with the
// observers given (a stop, say); a fault ends it too (r.steps says how far it got). Rows and contact events
// are computed as in a run and dropped as they come: memory is the state and the command log, bounded by
// bench_memory_bytes.
BenchResult bench_scene(const Scene& scene, long steps, const std::vector<RunObserver*>& observers = {});

// The command log's bytes at most for `steps` steps of the scene, which the command line bounds.
double bench_memory_bytes(const Scene& scene, long steps);

// Repeated benches of one scene as one JSON object: the run of median wall time in full (its stages),
// with the median, minimum and maximum over the runs of the wall time, Box2D alone and their ratio (taken
// run by run, so that it holds while the machine's speed drifts).
std::string to_json(const Scene& scene, const std::vector<BenchResult>& runs);

}  // namespace tubeswarm

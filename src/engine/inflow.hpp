// Robots arriving at the entrance while the run goes on, and exited robots recycled to it (robots.inflow,
// robots.recycle; docs/traffic.md): the stages. Ids are never reused for another robot: an arrival takes the
// next id reserved for arrivals, and a recycled robot keeps its own and counts a lap. What they keep is
// State::Inflow (state.hpp).
#pragma once

namespace tubeswarm {

struct Scene;
struct State;


// At t = 0: the placed robots in the tube, the reserved ones waiting, nothing owed.
void start_inflow(const Scene& scene, State& state);
// A robot that reached C(L) with recycling on: out of the world, queued for the entrance.
void recycle_robot(State& state, int robot);
// The stage at the step's end (after exits): this step's arrivals join the queue, and the queue enters the
// tube while slots on C(at) are free (no robot in the tube within `clearance` of a slot's centre).
void admit_arrivals(const Scene& scene, State& state);

}  // namespace tubeswarm

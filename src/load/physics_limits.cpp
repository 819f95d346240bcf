#include "load/physics_limits.hpp"

#include <algorithm>
#include <limits>

#include "engine/physics.hpp"
#include "engine/robot_model.hpp"

namespace tubeswarm::load {

void check_physics(const Scene& s, const GivenFields& given) {
  const double dt = s.simulation.dt, v_max = s.controller.v_max;
  if (v_max * dt > kMaxStepTranslation)  // the defaults are far below: one of the two was given
    (given.v_max ? *given.v_max : *given.dt)
        .fail("v_max x dt = " + fmt(v_max * dt) + " m a step, more than the " + fmt(kMaxStepTranslation) +
              " m Box2D moves a body in one step (b2_maxTranslation), so robots would move slower than commanded: "
              "expected v_max at most " + fmt(kMaxStepTranslation / dt) + " m/s at dt = " + fmt(dt) + " s, or a smaller dt");
  if (model_spec(s.robots.model).turns && s.robots.max_turn_rate * dt > kMaxStepRotation)
    (given.max_turn_rate ? *given.max_turn_rate : *given.dt)
        .fail("max_turn_rate x dt = " + fmt(s.robots.max_turn_rate * dt) + " rad a step, more than the " +
              fmt(kMaxStepRotation) + " rad Box2D turns a body in one step (b2_maxRotation): expected max_turn_rate at "
              "most " + fmt(kMaxStepRotation / dt) + " rad/s at dt = " + fmt(dt) + " s, or a smaller dt");
  const double sigma_v = s.robots.velocity_noise;
  if ((v_max + kNoiseReach * sigma_v) * dt > kMaxStepTranslation)
    given.velocity_noise->fail("(v_max + " + fmt(kNoiseReach) + " sigma) x dt = " + fmt((v_max + kNoiseReach * sigma_v) * dt) +
                          " m a step, more than the " + fmt(kMaxStepTranslation) + " m Box2D moves a body in one step "
                          "(b2_maxTranslation): expected a velocity noise of at most " +
                          fmt((kMaxStepTranslation / dt - v_max) / kNoiseReach) + " m/s");
  // The narrowest half width the swarm meets, from the sampled cross-sections.
  double narrowest = std::numeric_limits<double>::infinity(), at = 0.0;
  double widest = 0.0;
  for (double l : s.tube.samples(std::min(0.05, s.tube.length() / 64.0))) {
    const double rc = s.tube.r_c(l).value;
    if (rc < narrowest) narrowest = rc, at = l;
    widest = std::max(widest, rc);
  }
  if (s.robots.body_radius >= narrowest && given.body_radius)
    given.body_radius->fail("a body of radius " + fmt(s.robots.body_radius) + " m cannot pass the tube's narrowest " +
                       "cross-section, of half width r_c = " + fmt(narrowest) + " m at l = " + fmt(at) +
                       " m, without touching its walls: expected a body_radius below it");
  if (s.robots.position_noise > 2.0 * widest)
    given.position_noise->fail("a position noise of " + fmt(s.robots.position_noise) + " m is more than the tube's widest " +
                          "width, " + fmt(2.0 * widest) + " m: a robot's position would say nothing of where it is in "
                          "the tube; expected at most that");
  if (s.controller.h > s.tube.length() && given.h)
    given.h->fail("a bandwidth h = " + fmt(s.controller.h) + " m longer than the tube (" + fmt(s.tube.length()) +
                     " m) smooths the density estimate to one constant along it: expected h at most the tube's length");
}

}  // namespace tubeswarm::load

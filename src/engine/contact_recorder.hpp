// Box2D's contact callbacks turned into ContactEvents (contacts.hpp): the one place, with physics.cpp, that
// sees Box2D's contact types.
#pragma once

#include <unordered_map>
#include <vector>

#include <box2d/box2d.h>

#include "engine/contacts.hpp"

namespace tubeswarm {

// A body's user data: robot index + 1, or 0 for the walls; a wall fixture's user data: its side + 1.
constexpr uintptr_t kWallTag = 0;

class ContactRecorder : public b2ContactListener {
 public:
  // `lower_vertices`: the vertices of p_d's chain, which runs backwards, so that Box2D's child k of it is
  // edge lower_vertices - 2 - k of p_d (modulo lower_vertices on a closed loop).
  explicit ContactRecorder(int lower_vertices = 0) : lower_vertices_(lower_vertices) {}
  void BeginContact(b2Contact* contact) override;
  void EndContact(b2Contact* contact) override;
  void PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) override;
  // Events since the last clear(), in Box2D's order; their time and step are the caller's to stamp.
  const std::vector<ContactEvent>& pending() const { return pending_; }
  void clear() { pending_.clear(); }

 private:
  ContactEvent describe(b2Contact* contact) const;

  int lower_vertices_;
  std::vector<ContactEvent> pending_;
  std::unordered_map<const b2Contact*, ContactEvent> open_;  // touching now: the begin, with the largest depth and impulse
};

}  // namespace tubeswarm

#include "engine/physics.hpp"

#include <algorithm>

#include <box2d/box2d.h>

#include "engine/contact_recorder.hpp"
#include "engine/scene.hpp"

namespace tubeswarm {

namespace {

// Continuous collision (Box2D's time of impact) is needed only when a disc could cross a thin wall in
// one step; below this fraction of r_s per step it cannot, and TOI would be a third of the step's cost.
constexpr double kTunnelingFraction = 0.25;

b2Vec2 to_b2(const Vec2& v) { return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); }

// A chain along `points`; Box2D collides only on the right of the direction of travel.
void add_chain(b2Body* ground, std::vector<Vec2> points, bool reverse, bool loop, uintptr_t tag) {
  if (reverse) std::reverse(points.begin(), points.end());
  std::vector<b2Vec2> v;
  v.reserve(points.size());
  for (const Vec2& p : points) v.push_back(to_b2(p));
  b2ChainShape chain;
  const int n = static_cast<int>(v.size());
  if (loop) {
    chain.CreateLoop(v.data(), n);
  } else {
    // Ghost vertices continue the end segments straight.
    const b2Vec2 prev = v[0] + (v[0] - v[1]), next = v[n - 1] + (v[n - 1] - v[n - 2]);
    chain.CreateChain(v.data(), n, prev, next);
  }
  b2FixtureDef fixture;
  fixture.shape = &chain;
  fixture.userData.pointer = tag;  // which wall, for the contact record
  // No skin: Box2D's default b2_polygonRadius (0.01 m) would report contacts before discs touch. Set on
  // the fixture's own copy, since b2ChainShape::Clone resets the radius.
  ground->CreateFixture(&fixture)->GetShape()->m_radius = 0.0f;
}

}  // namespace

struct PhysicsWorld::Box2d {
  explicit Box2d(int lower_vertices) : world(b2Vec2(0.0f, 0.0f)), recorder(lower_vertices) {}
  b2World world;
  std::vector<b2Body*> bodies;  // nullptr while a robot is out of the world (left, or waiting to enter)
  ContactRecorder recorder;
  float radius = 0.0f;          // [m] every body's disc
  bool turn = false;            // bodies rotate (unicycles)
};

static_assert(kMaxStepTranslation == b2_maxTranslation, "Box2D's b2_maxTranslation changed: see physics.hpp");
static_assert(static_cast<float>(kMaxStepRotation) == static_cast<float>(b2_maxRotation),
              "Box2D's b2_maxRotation changed: see physics.hpp");

PhysicsWorld::PhysicsWorld(const Scene& scene, const std::vector<double>& headings, bool turn)
    : box2d_(std::make_unique<Box2d>(static_cast<int>(scene.walls.lower().size()))) {
  b2World& world = box2d_->world;
  world.SetAllowSleeping(false);
  world.SetContinuousPhysics(scene.controller.v_max * scene.simulation.dt >
                             kTunnelingFraction * std::min(scene.robots.safety_radius, scene.robots.body_radius));
  world.SetContactListener(&box2d_->recorder);

  b2BodyDef ground_def;
  ground_def.userData.pointer = kWallTag;
  b2Body* ground = world.CreateBody(&ground_def);
  // The interior lies at -n_c from p_u (right of increasing l) and at +n_c from p_d (left of it).
  add_chain(ground, scene.walls.upper(), false, scene.walls.closed(), 1);  // side 0 + 1
  add_chain(ground, scene.walls.lower(), true, scene.walls.closed(), 2);
  if (scene.arena.present) {  // the floor's edges, clockwise: their colliding side is the arena's inside
    const Vec2 lo = scene.arena.lo, hi = scene.arena.hi;
    add_chain(ground, {{lo.x(), hi.y()}, hi, {hi.x(), lo.y()}, lo}, false, true, 3);  // side 2 + 1
  }

  box2d_->radius = static_cast<float>(scene.robots.body_radius);
  box2d_->turn = turn;
  box2d_->bodies.assign(static_cast<size_t>(scene.robot_count()), nullptr);  // arrivals' ids: no body yet
  for (int i = 0; i < scene.placed_count(); ++i)
    add(i, scene.initial_positions[i], headings.empty() ? 0.0 : headings[static_cast<size_t>(i)]);
}

void PhysicsWorld::add(int robot, const Vec2& centre, double heading) {
  b2CircleShape disc;
  disc.m_radius = box2d_->radius;
  b2FixtureDef fixture;
  fixture.shape = &disc;
  fixture.density = 1.0f;
  fixture.friction = 0.0f;
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.fixedRotation = !box2d_->turn;
  def.position = to_b2(centre);
  def.angle = static_cast<float>(heading);
  def.userData.pointer = static_cast<uintptr_t>(robot) + 1;
  b2Body* body = box2d_->world.CreateBody(&def);
  body->CreateFixture(&fixture);
  box2d_->bodies[static_cast<size_t>(robot)] = body;
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::drive(int robot, const BodyMotion& motion) {
  b2Body* body = box2d_->bodies[static_cast<size_t>(robot)];
  body->SetLinearVelocity(to_b2(motion.velocity));
  body->SetAngularVelocity(static_cast<float>(motion.turn_rate));
}

void PhysicsWorld::step(double dt, int velocity_iterations, int position_iterations) {
  box2d_->world.Step(static_cast<float>(dt), velocity_iterations, position_iterations);
}

Vec2 PhysicsWorld::position(int robot) const {
  const b2Vec2 p = box2d_->bodies[static_cast<size_t>(robot)]->GetPosition();
  return {p.x, p.y};
}

double PhysicsWorld::heading(int robot) const { return box2d_->bodies[static_cast<size_t>(robot)]->GetAngle(); }

void PhysicsWorld::remove(int robot) {
  b2Body*& body = box2d_->bodies[static_cast<size_t>(robot)];
  box2d_->world.DestroyBody(body);
  body = nullptr;
}

bool PhysicsWorld::present(int robot) const { return box2d_->bodies[static_cast<size_t>(robot)] != nullptr; }

bool PhysicsWorld::touching(int robot) const {
  const b2Body* body = box2d_->bodies[static_cast<size_t>(robot)];
  if (body == nullptr) return false;
  for (const b2ContactEdge* e = body->GetContactList(); e != nullptr; e = e->next)
    if (e->contact->IsTouching()) return true;
  return false;
}

const std::vector<ContactEvent>& PhysicsWorld::contacts() const { return box2d_->recorder.pending(); }

void PhysicsWorld::clear_contacts() { box2d_->recorder.clear(); }

}  // namespace tubeswarm

#include <box2d/box2d.h>

#include <gtest/gtest.h>

namespace {

// Box2D's own calls reach the silenced timer: a world of 400 colliding discs, which takes hundreds of
// microseconds a step, reports no time in its profile, while its bodies still move and touch.
TEST(Box2dTimer, BoxTwoDsOwnProfilingReadsNoClock) {
  b2World world(b2Vec2(0.0f, 0.0f));
  b2CircleShape disc;
  disc.m_radius = 0.5f;
  for (int k = 0; k < 400; ++k) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(static_cast<float>(k % 20) * 0.9f, static_cast<float>(k / 20) * 0.9f);  // overlapping
    world.CreateBody(&def)->CreateFixture(&disc, 1.0f);
  }
  const b2Vec2 start = world.GetBodyList()->GetPosition();
  float profiled = 0.0f;
  for (int step = 0; step < 20; ++step) {
    world.Step(0.01f, 8, 3);
    const b2Profile& p = world.GetProfile();
    profiled += p.step + p.collide + p.solve + p.solveInit + p.solveVelocity + p.solvePosition + p.broadphase;
  }
  EXPECT_EQ(profiled, 0.0f);
  EXPECT_GT(world.GetContactCount(), 0);
  EXPECT_GT((world.GetBodyList()->GetPosition() - start).Length(), 0.01f);  // pushed apart: the steps ran
}

}  // namespace

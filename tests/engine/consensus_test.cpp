// The reports the decentralized controller's robots exchange (src/engine/consensus.hpp): how far a report travels
// per step, what loss, a split and a farewell do, and that the losses follow the seed alone.
#include <algorithm>

#include <gtest/gtest.h>

#include "engine/consensus.hpp"

namespace tubeswarm {
namespace {

// n robots on a line, `spacing` apart, l = their x.
struct Line {
  Eigen::Matrix2Xd pos;
  std::vector<int> active;
  std::vector<double> l;
  Line(int n, double spacing) : pos(2, n), l(n) {
    for (int i = 0; i < n; ++i) {
      pos.col(i) = Vec2(spacing * i, 0.0);
      l[i] = spacing * i;
      active.push_back(i);
    }
  }
};

std::vector<std::pair<int, int>> exchange(ReportConsensus& c, long step, const Line& line) {
  std::vector<std::pair<int, int>> links;
  c.exchange(step, line.pos, line.active, line.l, [&](int a, int b) { links.emplace_back(a, b); });
  return links;
}

size_t heard_by(const ReportConsensus& c, int i, long step) {
  std::vector<double> l;
  c.believed_l(i, step, l);
  return l.size();
}

TEST(Consensus, WithNoHopDelayAReportCrossesTheWholeComponentWithinTheStep) {
  const Line line(6, 1.0);  // a chain: each robot reaches only its neighbours
  ReportConsensus c(6, {.comm_radius = 1.5, .hop_steps = 0, .lifetime_steps = 50});
  const auto links = exchange(c, 0, line);
  EXPECT_EQ(links.size(), 5u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(heard_by(c, i, 0), 6u) << "robot " << i;
}

TEST(Consensus, AReportTakesHopStepsPerHop) {
  const Line line(6, 1.0);
  ReportConsensus c(6, {.comm_radius = 1.5, .hop_steps = 2, .lifetime_steps = 50});
  // Robot 0's report of step 0 reaches robot k (k hops away) at step 2k.
  for (long step = 0; step <= 10; ++step) {
    exchange(c, step, line);
    std::vector<double> l;
    c.believed_l(5, step, l);
    const bool knows_0 = std::find(l.begin(), l.end(), 0.0) != l.end();
    EXPECT_EQ(knows_0, step >= 10) << "step " << step;
  }
}

TEST(Consensus, ASplitSwarmForgetsTheOtherPartAfterTheLifetime) {
  Line line(4, 1.0);
  ReportConsensus c(4, {.comm_radius = 1.5, .hop_steps = 1, .lifetime_steps = 5});
  for (long step = 0; step < 10; ++step) exchange(c, step, line);
  EXPECT_EQ(heard_by(c, 0, 9), 4u);
  for (int i = 2; i < 4; ++i) line.pos(0, i) += 10.0;  // robots 2 and 3 out of reach
  std::vector<std::pair<int, int>> links;
  for (long step = 10; step < 30; ++step) {
    links = exchange(c, step, line);
    if (step <= 12) EXPECT_EQ(heard_by(c, 0, step), 4u) << "step " << step;  // still fresh
  }
  EXPECT_EQ(heard_by(c, 0, 29), 2u);
  EXPECT_EQ(connected_components(4, line.active, links), 2);
}

// The lifetime to the step: the last report robot 0 heard of robot 1 was measured at step 9, so with a
// lifetime of 5 steps it is believed through step 14 (14 - 9 = 5) and forgotten at step 15.
TEST(Consensus, AReportIsBelievedForExactlyItsLifetimeAndForgottenTheStepAfter) {
  Line line(2, 1.0);
  ReportConsensus c(2, {.comm_radius = 1.5, .hop_steps = 0, .lifetime_steps = 5});
  for (long step = 0; step < 10; ++step) exchange(c, step, line);
  line.pos(0, 1) += 10.0;  // out of reach from step 10 on
  for (long step = 10; step <= 16; ++step) {
    exchange(c, step, line);
    EXPECT_EQ(heard_by(c, 0, step), step <= 14 ? 2u : 1u) << "step " << step;
  }
}

TEST(Consensus, ARobotThatLeavesSaysSoAndIsNoLongerCounted) {
  Line line(3, 1.0);
  ReportConsensus c(3, {.comm_radius = 1.5, .hop_steps = 0, .lifetime_steps = 1000});
  exchange(c, 0, line);
  line.active = {0, 1};  // robot 2 has left: its farewell goes out from where it was
  exchange(c, 1, line);
  std::vector<double> l;
  c.believed_l(0, 1, l);
  EXPECT_EQ(l, (std::vector<double>{0.0, 1.0}));
}

TEST(Consensus, LossesFollowTheSeedAloneAndTheirRate) {
  const Line line(30, 0.5);
  auto run = [&](std::uint64_t seed) {
    ReportConsensus c(30, {.comm_radius = 2.0, .hop_steps = 1, .message_loss = 0.5, .lifetime_steps = 50, .seed = seed});
    for (long step = 0; step < 200; ++step) exchange(c, step, line);
    return std::pair{c.messages_sent(), c.messages_lost()};
  };
  const auto a = run(7), b = run(7), other = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.second, other.second);
  EXPECT_NEAR(static_cast<double>(a.second) / static_cast<double>(a.first), 0.5, 0.02);
}

TEST(Consensus, ComponentsCountTheGraphsPieces) {
  EXPECT_EQ(connected_components(5, {0, 1, 2, 3, 4}, {}), 5);
  EXPECT_EQ(connected_components(5, {0, 1, 2, 3, 4}, {{0, 1}, {3, 4}, {1, 2}}), 2);
  EXPECT_EQ(connected_components(5, {1, 3}, {{1, 3}}), 1);
}

}  // namespace
}  // namespace tubeswarm

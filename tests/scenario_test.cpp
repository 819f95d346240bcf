// The paper's claims on its main scenario (model.md section 6), over the full 30 s.
#include <gtest/gtest.h>

#include "metrics.hpp"
#include "simulation.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

struct Outcome {
  State state;
  double amd_mean;
};

Outcome run_paper(const std::string& controller) {
  const Scene scene = load_scene(test::source_path("scenes/paper_narrow.yaml"), {"controller.type=" + controller});
  State state = initial_state(scene);
  EXPECT_EQ(run(scene, state), RunOutcome::Completed);
  const double amd = amd_mean(state.rows, 5.0);
  return {std::move(state), amd};
}

class PaperScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    flow_ = new Outcome(run_paper("flow_adaptive"));
    baseline_ = new Outcome(run_paper("baseline"));
  }
  static void TearDownTestSuite() {
    delete flow_;
    delete baseline_;
  }
  static Outcome* flow_;
  static Outcome* baseline_;
};
Outcome* PaperScenario::flow_ = nullptr;
Outcome* PaperScenario::baseline_ = nullptr;

TEST_F(PaperScenario, FlowAdaptiveIsCollisionFreeByBox2DsContacts) {
  EXPECT_EQ(flow_->state.contacts_robot_robot, 0);
  EXPECT_EQ(flow_->state.contacts_robot_wall, 0);
}

TEST_F(PaperScenario, FlowAdaptiveKeepsRobotsApartAndOffTheWalls) {
  EXPECT_GT(flow_->state.min_robot_distance, 1.0);  // 2 r_s
  EXPECT_GT(flow_->state.min_wall_distance, 0.5);   // r_s
}

TEST_F(PaperScenario, ThreeToFiveRobotsLeaveUnderFlowAdaptiveByThirtySeconds) {
  EXPECT_GE(flow_->state.exited(), 3);
  EXPECT_LE(flow_->state.exited(), 5);
}

TEST_F(PaperScenario, NoRobotLeavesUnderTheBaseline) { EXPECT_EQ(baseline_->state.exited(), 0); }

TEST_F(PaperScenario, MeanAmdFromFiveSecondsIsLargerUnderFlowAdaptive) {
  EXPECT_GT(flow_->amd_mean, baseline_->amd_mean);
}

TEST_F(PaperScenario, BothRunTheFullDurationWithARowEveryTenthOfASecond) {
  for (const Outcome* o : {flow_, baseline_}) {
    EXPECT_EQ(o->state.step, 3000);
    ASSERT_EQ(o->state.rows.size(), 301u);
    EXPECT_NEAR(o->state.rows.back().t, 30.0, 1e-9);
  }
}

}  // namespace
}  // namespace tubeswarm

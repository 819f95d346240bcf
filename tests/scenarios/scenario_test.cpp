// The paper's claims on its main scenario (model.md section 6), over the full 30 s, against the authors' own
// time series (../shared/reference, produced by their MATLAB code under Octave).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/metrics.hpp"
#include "engine/simulation.hpp"
#include "observers.hpp"
#include "run/run.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

struct Outcome {
  State state;
  std::vector<MetricsRow> rows;
  double amd_mean;
};

Outcome run_paper(const std::string& controller) {
  const Scene scene = load_scene(test::source_path("scenes/paper_narrow.yaml"), {"controller.type=" + controller});
  State state = initial_state(scene);
  test::RowLog log;
  EXPECT_EQ(run(scene, state, {&log}), RunOutcome::Completed);
  const double amd = amd_mean(log.rows, 5.0);
  return {std::move(state), std::move(log.rows), amd};
}

// The reference's figures, as its CSVs hold them (its "t = 30" is its last row, t = 29.99). The CSVs are beside
// the repository, not in it; ReferenceFiguresAreTheCsvs checks these against them where they are present.
constexpr double kReferenceTimes[] = {5, 10, 20, 30};
constexpr double kReferenceAmdFlow[] = {1.5544616515148124, 1.8107632475256423, 3.0647441406480112, 3.1706144559016489};
constexpr double kReferenceAmdBaseline[] = {1.1964385593580993, 1.2307906550640646, 1.2945892082938826, 1.3053953149455728};
constexpr double kReferenceExits[] = {25.53, 27.00, 28.21, 29.42};

// Tolerances from the measured spread of runs that should be equivalent: the paper scene with its placement
// moved by 1e-6 m (robots.placement.0.jitter=1e-6, seeds 1 to 6; docs/testing.md). The single-file sections make
// the flow-adaptive run chaotic: its AMD ranged +0.7..+1.6 % of the reference's at 5 s, +1.4..+4.4 % at 10 s,
// +0.4..-5.5 % at 20 s and -2.7..-10.4 % at 30 s, and its exits 0.02 to 0.26 s after the reference's. The
// baseline's AMD stayed within 3.2 %. Each tolerance is about 1.5 times the widest spread, rounded.
constexpr double kAmdToleranceFlow[] = {0.03, 0.07, 0.09, 0.15};
constexpr double kAmdToleranceBaseline = 0.05;
constexpr double kExitTolerance = 0.4;  // [s]

double amd_at(const Outcome& s, double t) {
  for (const MetricsRow& r : s.rows)
    if (std::abs(r.t - t) < 1e-9) return r.amd;
  ADD_FAILURE() << "no metrics row at t = " << t;
  return NAN;
}

double density_error_at(const Outcome& s, double t) {
  for (const MetricsRow& r : s.rows)
    if (std::abs(r.t - t) < 1e-9) return r.density_l2_error;
  ADD_FAILURE() << "no metrics row at t = " << t;
  return NAN;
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
  for (const EnvelopeEvent& e : flow_->state.envelope.events()) EXPECT_FALSE(e.breach()) << to_string(e.kind);
}

TEST_F(PaperScenario, FlowAdaptiveKeepsRobotsApartAndOffTheWalls) {
  EXPECT_GT(flow_->state.min_robot_distance, 1.0);  // 2 r_s
  EXPECT_GT(flow_->state.min_wall_distance, 0.5);   // r_s
}

TEST_F(PaperScenario, TheBaselineIsCollisionFreeAndKeepsTheEnvelopeToo) {
  // The paper's claims hold for both controllers. The baseline's wall margin is thin (0.505 m against
  // r_s = 0.5): moved by 1e-6 m, its placement touches the wall (docs/safety.md); this is the placement shipped.
  EXPECT_EQ(baseline_->state.contacts_robot_robot, 0);
  EXPECT_EQ(baseline_->state.contacts_robot_wall, 0);
  EXPECT_GT(baseline_->state.min_robot_distance, 1.0);
  EXPECT_GT(baseline_->state.min_wall_distance, 0.5);
  EXPECT_GT(baseline_->state.min_section_wall_distance, 0.5);
}

TEST_F(PaperScenario, FourRobotsLeaveUnderFlowAdaptiveNearTheAuthorsExitTimes) {
  std::vector<double> exits;
  for (double t : flow_->state.exit_time)
    if (!std::isnan(t)) exits.push_back(t);
  std::sort(exits.begin(), exits.end());
  ASSERT_EQ(exits.size(), 4u);
  for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(exits[k], kReferenceExits[k], kExitTolerance) << "exit " << k;
}

TEST_F(PaperScenario, NoRobotLeavesUnderTheBaseline) { EXPECT_EQ(baseline_->state.exited(), 0); }

TEST_F(PaperScenario, AmdFollowsTheAuthorsTimeSeriesUnderBothControllers) {
  for (size_t k = 0; k < 4; ++k) {
    const double t = kReferenceTimes[k];
    const double flow = amd_at(*flow_, t), base = amd_at(*baseline_, t);
    EXPECT_NEAR(flow / kReferenceAmdFlow[k], 1.0, kAmdToleranceFlow[k]) << "flow_adaptive at t = " << t;
    EXPECT_NEAR(base / kReferenceAmdBaseline[k], 1.0, kAmdToleranceBaseline) << "baseline at t = " << t;
  }
}

TEST_F(PaperScenario, MeanAmdFromFiveSecondsIsLargerUnderFlowAdaptive) {
  EXPECT_GT(flow_->amd_mean, baseline_->amd_mean);
  EXPECT_GT(flow_->amd_mean, 1.5 * baseline_->amd_mean);  // 2.58 against 1.28 m: the paper's Fig. (AMD) gap
}

TEST_F(PaperScenario, TheDensityErrorSettlesAndStaysBelowTheBaselines) {
  // Measured: flow-adaptive 0.063 at 10 s, 0.023 at 20 s; the baseline 0.090 and 0.042 (docs/results.md).
  const double peak = density_error_at(*flow_, 10.0), settled = density_error_at(*flow_, 20.0);
  EXPECT_LT(settled, 0.5 * peak);
  for (double t : {5.0, 10.0, 15.0, 20.0, 25.0})
    EXPECT_LT(density_error_at(*flow_, t), density_error_at(*baseline_, t)) << "t = " << t;
}

TEST_F(PaperScenario, BothRunTheFullDurationWithARowEveryTenthOfASecond) {
  for (const Outcome* o : {flow_, baseline_}) {
    EXPECT_EQ(o->state.step, 3000);
    ASSERT_EQ(o->rows.size(), 301u);
    EXPECT_NEAR(o->rows.back().t, 30.0, 1e-9);
  }
}

// The constants above are the reference's own numbers.
TEST(PaperReference, FiguresAreTheCsvs) {
  const std::filesystem::path dir = std::filesystem::path(TUBESWARM_SOURCE_DIR) / ".." / "shared" / "reference";
  if (!std::filesystem::exists(dir / "paper_narrow_flow_adaptive.csv"))
    GTEST_SKIP() << "no " << dir << " beside this checkout";
  for (const auto& [file, amd] : {std::pair{"paper_narrow_flow_adaptive.csv", kReferenceAmdFlow},
                                  std::pair{"paper_narrow_baseline.csv", kReferenceAmdBaseline}}) {
    std::istringstream in(test::read_file(dir / file));
    std::string line;
    std::getline(in, line);  // t,N_in_tube,exits_cum,AMD,...
    std::vector<std::pair<double, double>> rows;  // t, AMD
    std::vector<double> exit_times;
    int exited = 0;
    while (std::getline(in, line)) {
      std::istringstream cells(line);
      std::string t, n, exits, a;
      std::getline(cells, t, ',');
      std::getline(cells, n, ',');
      std::getline(cells, exits, ',');
      std::getline(cells, a, ',');
      rows.emplace_back(std::stod(t), std::stod(a));
      for (; exited < std::stoi(exits); ++exited) exit_times.push_back(std::stod(t));
    }
    if (amd == kReferenceAmdFlow) {
      ASSERT_EQ(exit_times.size(), 4u);
      for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(exit_times[k], kReferenceExits[k], 1e-9);
    } else {
      EXPECT_TRUE(exit_times.empty());
    }
    for (size_t k = 0; k < 4; ++k) {
      const auto nearest = *std::min_element(rows.begin(), rows.end(), [&](const auto& x, const auto& y) {
        return std::abs(x.first - kReferenceTimes[k]) < std::abs(y.first - kReferenceTimes[k]);
      });
      EXPECT_EQ(nearest.second, amd[k]) << file << " at t = " << kReferenceTimes[k];
    }
  }
}

}  // namespace
}  // namespace tubeswarm

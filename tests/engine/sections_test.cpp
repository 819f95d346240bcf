// Flux through cross-sections (src/engine/sections.cpp): net crossings against a count made here from each
// robot's l before and after every step, on an open tube and a loop, and the density and speed of a section's
// window against the robots placed in it.
#include "engine/sections.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/simulation.hpp"
#include "test_support.hpp"

namespace tubeswarm {
namespace {

TEST(Crossings, CountThePassagesOfASectionAndItsCopiesOnALoop) {
  EXPECT_EQ(crossings_between(1.0, 2.0, 1.5, INFINITY), 1);
  EXPECT_EQ(crossings_between(2.0, 1.0, 1.5, INFINITY), -1);
  EXPECT_EQ(crossings_between(1.0, 1.5, 1.5, INFINITY), 1) << "reaching the section is crossing it";
  EXPECT_EQ(crossings_between(1.5, 2.0, 1.5, INFINITY), 0) << "leaving it is not crossing it again";
  EXPECT_EQ(crossings_between(9.5, 10.5, 0.0, 10.0), 1) << "C(0) = C(L) on a loop of 10 m";
  EXPECT_EQ(crossings_between(0.5, -0.5, 0.0, 10.0), -1);
  EXPECT_EQ(crossings_between(3.0, 4.0, 0.0, 10.0), 0);
}

// Each robot's l before and after each step, counted here: +1 forward over l_k, -1 back.
TEST(Sections, TheirCrossingsAreEveryRobotsPassagesCountedFromItsL) {
  const Scene s = test::scene_from(test::straight_tube_yaml(
      30, 2.5, "    - grid: {origin: [2, -1.6], rows: 3, columns: 4, spacing: [1.2, 1.6]}\n",
      "simulation: {duration: 20}\noutput: {sections: [5, 12.5, 30], measure_from: 6}\n"));
  State st = initial_state(s);
  const std::vector<double>& sections = s.output.sections;
  std::vector<long> counted(sections.size(), 0), counted_late(sections.size(), 0);
  std::vector<double> before(static_cast<size_t>(s.robot_count()));
  for (long k = 0; k < s.total_steps(); ++k) {
    std::vector<int> was = st.active;
    for (int i : was) before[i] = st.coord[i].l;
    step(s, st);
    for (int i : was)
      for (size_t j = 0; j < sections.size(); ++j) {
        const double a = before[i], b = st.coord[i].l;
        const long n = (a < sections[j] && sections[j] <= b) - (b < sections[j] && sections[j] <= a);
        counted[j] += n;
        if (st.time >= 6.0) counted_late[j] += n;
      }
  }
  for (size_t j = 0; j < sections.size(); ++j) {
    EXPECT_EQ(st.section_counts.crossings[j], counted[j]) << "section " << j;
    EXPECT_EQ(st.section_counts.measured[j], counted_late[j]) << "section " << j;
  }
  EXPECT_EQ(counted[2], 12) << "every robot passed C(L) once: the exit is a section like any";
  EXPECT_EQ(st.exited(), 12);
}

TEST(Sections, TheWindowsDensityAndSpeedAreThoseOfTheRobotsInIt) {
  // Three robots within 1 m of l = 10 (the window is 2 m, section_length) and one far off; after one
  // baseline step each moves at k1 = 2 m/s along +x, so dl/dt = 2.
  const Scene s = test::scene_from(test::straight_tube_yaml(
      30, 3, "    - positions: [[9.3, 0], [10, -1.5], [10.6, 1.5], [20, 0]]\n",
      "controller: {type: baseline}\noutput: {sections: [10], section_length: 2}\n"));
  State st = initial_state(s);
  step(s, st);
  const std::vector<SectionMeasure> m = measure_sections(s, st);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].count, 3);
  EXPECT_DOUBLE_EQ(m[0].density, 3.0 / 2.0) << "robots per metre of tube";
  EXPECT_NEAR(m[0].speed, 2.0, 1e-6);
  EXPECT_EQ(st.section_counts.crossings[0], 0) << "none has reached l = 10 yet";
}

}  // namespace
}  // namespace tubeswarm

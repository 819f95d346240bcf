#include "engine/metrics.hpp"
#include "run/csv_tables.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace tubeswarm {
namespace {

TEST(Metrics, CsvHasExactlyTheDocumentedColumnsAndRoundTripsNumbers) {
  MetricsRow r;
  r.t = 0.1;
  r.in_tube = 25;
  r.amd = 1.0 / 3.0;
  r.min_robot_distance = NAN;
  r.contacts_robot_wall = 2;
  r.exit_rate = 0.4;
  r.filtered = 7;
  r.filter_change_max = 0.25;
  r.filter_infeasible = 1;
  const std::string csv = metrics_csv({r});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,in_tube,exited,amd,min_robot_distance,min_wall_distance,density_l2_error,contacts_robot_robot,"
            "contacts_robot_wall,exit_rate,filtered,filter_change_max,filter_infeasible");
  EXPECT_NE(csv.find("0.1,25,0,0.3333333333333333,nan,0,0,0,2,0.4,7,0.25,1\n"), std::string::npos) << csv;
}

TEST(Metrics, AmdMeanAveragesRowsFromTheWindowStart) {
  std::vector<MetricsRow> rows(4);
  for (int k = 0; k < 4; ++k) {
    rows[k].t = 2.5 * k;
    rows[k].amd = k;
  }
  EXPECT_DOUBLE_EQ(amd_mean(rows, 5.0), 2.5);
  EXPECT_TRUE(std::isnan(amd_mean(rows, 50.0)));
}

}  // namespace
}  // namespace tubeswarm

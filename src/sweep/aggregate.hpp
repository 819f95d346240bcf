// A sweep's tables, from its runs' summary.json: DIR/runs.csv (a row per run, every summary field
// flattened), DIR/points.csv (a row per point: mean, standard deviation and 95 % interval of each metric,
// and the probability of any contact with its Wilson interval) and DIR/report.md.
#pragma once

#include <string>
#include <vector>

#include "sweep/statistics.hpp"
#include "sweep/sweep_plan.hpp"

namespace tubeswarm {

// What became of a run: "done", "failed" (with its error), "stopped" or "not run".
struct RunOutcomeRow {
  std::string status, error;
  int exit = 0;
};

// The metrics points.csv summarises, each from a run's summary.json.
struct PointMetric {
  const char* name;   // the column prefix: exits, first_exit_time, ...
  const char* label;  // for plots and the report
};
const std::vector<PointMetric>& point_metrics();

// One point's statistics over its done runs.
struct PointStats {
  long runs = 0, done = 0, failed = 0;
  std::vector<SampleSummary> metrics;  // in point_metrics() order
  Proportion contact;                  // runs with any contact, of the done ones
  // [s] medians, the runs that never reached the time counted as later than all; NaN if half never did
  double time_to_50_median = 0.0, time_to_90_median = 0.0, makespan_median = 0.0;
};

struct SweepTables {
  std::string runs_csv, points_csv;
  std::vector<PointStats> points;  // parallel to plan.points
  std::vector<std::string> worst;  // per point, the id of its worst done run (fewest exits, then smallest
                                   // minimum robot distance); empty if none is done
};

// The tables of `plan` from DIR/runs/<id>/summary.json; `outcomes` is parallel to plan.runs.
SweepTables sweep_tables(const std::string& dir, const SweepSpec& spec, const SweepPlan& plan,
                         const std::vector<RunOutcomeRow>& outcomes);

// DIR/report.md: what was run, the points table, the failed runs and the plots in DIR/plots.
std::string sweep_report(const SweepSpec& spec, const SweepPlan& plan, const std::vector<RunOutcomeRow>& outcomes,
                         const SweepTables& tables, const std::vector<std::string>& plots, const std::string& command);

}  // namespace tubeswarm

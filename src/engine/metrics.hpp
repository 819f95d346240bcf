// The metrics of model.md section 7, one row per output step.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace tubeswarm {

// What a metrics row holds of one section at its time.
struct SectionMeasure {
  double flux = 0.0;     // [robots/s] net crossings in the last output.exit_rate_window seconds over it
  double density = 0.0;  // [robots/m] robots within half of output.section_length of C(l_k) over that length
  double speed = 0.0;    // [m/s] their mean dl/dt = v_i . grad l(p_i) (NaN: none there)
  int count = 0;         // those robots
};

struct MetricsRow {
  double t = 0.0;                   // [s]
  int in_tube = 0;
  int exited = 0;
  double amd = 0.0;                 // [m] mean over robots in the tube of the nearest-neighbour distance
  double min_robot_distance = 0.0;  // [m] smallest centre-to-centre distance at t
  double min_wall_distance = 0.0;   // [m] smallest Euclidean centre-to-wall distance at t
  double density_l2_error = 0.0;    // ||rho_hat - rho_d||_L2(R_O)
  long contacts_robot_robot = 0;    // contacts begun up to t
  long contacts_robot_wall = 0;
  double exit_rate = 0.0;           // [robots/s] exits in the last output.exit_rate_window seconds over the window
  // The safety filter since the previous row: robot-steps whose command it replaced, the largest change,
  // robot-steps with no feasible velocity.
  long filtered = 0;
  double filter_change_max = 0.0;   // [m/s]
  long filter_infeasible = 0;
  // A controller that estimates (decentralized): its robots' estimates of the step's control against the
  // centralized values at the same positions, over the robots it controlled (NaN at t = 0).
  bool estimates = false;           // the columns below are written
  double l_b_error_mean = NAN, l_b_error_max = NAN;        // [m] |l_b,i - l_b|
  double l_f_error_mean = NAN, l_f_error_max = NAN;        // [m] |l_f,i - l_f|
  double rho_hat_error_mean = NAN, rho_hat_error_max = NAN;  // [1/m^2] |rho_hat_i - rho_hat(p_i)|
  double n_estimate_mean = NAN, n_estimate_min = NAN, n_estimate_max = NAN;  // N_i
  double graph_components = NAN;    // connected components of the communication graph
  double n_true = NAN;              // the robots the controller saw (not a column: in_tube at its step)
  // Arrivals (robots.inflow, robots.recycle): robots waiting at the entrance, and entries so far.
  bool inflow = false;              // the two columns are written
  long waiting = 0;
  long entered = 0;
  std::vector<SectionMeasure> sections;  // one per output.sections entry
};

// Mean AMD over rows with t >= from (NaN when there are none).
double amd_mean(const std::vector<MetricsRow>& rows, double from);

// What summary.json needs of every row, kept while the rows themselves stream to disk.
struct MetricsTotals {
  long rows = 0;
  double amd_sum = 0.0;  // [m] over the rows with t >= the AMD window's start and a defined AMD,
  long amd_rows = 0;     //     in row order: the same sum amd_mean makes
  MetricsRow last;       // the latest row (valid when rows > 0)
  double exit_rate_max = 0.0;  // [robots/s] the largest exit_rate of any row
  // Over the rows with estimates defined (summary.json's "estimates").
  long estimate_rows = 0;
  double l_b_error_sum = 0.0, l_f_error_sum = 0.0, rho_hat_error_sum = 0.0, n_error_sum = 0.0;
  double l_b_error_max = 0.0, l_f_error_max = 0.0, rho_hat_error_max = 0.0;
  double components_max = 0.0;

  // Over the rows with t >= output.measure_from (summary.json's "flow").
  long flow_rows = 0;
  double in_tube_sum = 0.0, waiting_sum = 0.0;
  struct Section {
    double density_sum = 0.0;  // [robots/m] over the rows
    double speed_sum = 0.0;    // [m/s] x robots, over the rows' robots near the section
    long robots = 0;
  };
  std::vector<Section> sections;

  void add(const MetricsRow& row, double amd_from, double measure_from = 0.0);
  double amd_mean() const;
};

}  // namespace tubeswarm

#include "engine/metrics.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace tubeswarm {

double amd_mean(const std::vector<MetricsRow>& rows, double from) {
  double sum = 0.0;
  int n = 0;
  for (const MetricsRow& r : rows)
    if (r.t >= from && std::isfinite(r.amd)) {
      sum += r.amd;
      ++n;
    }
  return n > 0 ? sum / n : NAN;
}

void MetricsTotals::add(const MetricsRow& row, double amd_from, double measure_from) {
  ++rows;
  if (row.t >= measure_from) {  // the measurement window's rows (output.measure_from)
    ++flow_rows;
    in_tube_sum += row.in_tube;
    waiting_sum += static_cast<double>(row.waiting);
    sections.resize(row.sections.size());
    for (size_t k = 0; k < row.sections.size(); ++k) {
      const SectionMeasure& m = row.sections[k];
      sections[k].density_sum += m.density;
      sections[k].robots += m.count;
      if (m.count > 0) sections[k].speed_sum += m.speed * m.count;  // robot-weighted: the space-mean speed
    }
  }
  last = row;
  exit_rate_max = std::max(exit_rate_max, row.exit_rate);
  if (row.estimates && std::isfinite(row.l_b_error_mean)) {
    ++estimate_rows;
    l_b_error_sum += row.l_b_error_mean;
    l_f_error_sum += row.l_f_error_mean;
    rho_hat_error_sum += row.rho_hat_error_mean;
    n_error_sum += std::abs(row.n_estimate_mean - row.n_true);
    l_b_error_max = std::max(l_b_error_max, row.l_b_error_max);
    l_f_error_max = std::max(l_f_error_max, row.l_f_error_max);
    rho_hat_error_max = std::max(rho_hat_error_max, row.rho_hat_error_max);
    components_max = std::max(components_max, row.graph_components);
  }
  if (row.t >= amd_from && std::isfinite(row.amd)) {
    amd_sum += row.amd;
    ++amd_rows;
  }
}

double MetricsTotals::amd_mean() const { return amd_rows > 0 ? amd_sum / static_cast<double>(amd_rows) : NAN; }

}  // namespace tubeswarm

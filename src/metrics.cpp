#include "metrics.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace tubeswarm {

const char* const kMetricsColumns =
    "t,in_tube,exited,amd,min_robot_distance,min_wall_distance,density_l2_error,"
    "contacts_robot_robot,contacts_robot_wall,exit_rate,filtered,filter_change_max,filter_infeasible";
const char* const kEstimateColumns =
    "l_b_error_mean,l_b_error_max,l_f_error_mean,l_f_error_max,rho_hat_error_mean,rho_hat_error_max,"
    "n_estimate_mean,n_estimate_min,n_estimate_max,graph_components";

std::string metrics_columns(bool estimates) {
  return estimates ? std::string(kMetricsColumns) + ',' + kEstimateColumns : std::string(kMetricsColumns);
}

void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

namespace {
void put(std::string& out, double v) { append_number(out, v); }
}  // namespace

std::string metrics_csv(const std::vector<MetricsRow>& rows) {
  return metrics_columns(!rows.empty() && rows.front().estimates) + '\n' + metrics_csv_rows(rows);
}

std::string metrics_csv_rows(const std::vector<MetricsRow>& rows) {
  std::string out;
  for (const MetricsRow& r : rows) {
    put(out, r.t);
    out += ',' + std::to_string(r.in_tube) + ',' + std::to_string(r.exited) + ',';
    put(out, r.amd);
    out += ',';
    put(out, r.min_robot_distance);
    out += ',';
    put(out, r.min_wall_distance);
    out += ',';
    put(out, r.density_l2_error);
    out += ',' + std::to_string(r.contacts_robot_robot) + ',' + std::to_string(r.contacts_robot_wall) + ',';
    put(out, r.exit_rate);
    out += ',' + std::to_string(r.filtered) + ',';
    put(out, r.filter_change_max);
    out += ',' + std::to_string(r.filter_infeasible);
    if (r.estimates)
      for (double v : {r.l_b_error_mean, r.l_b_error_max, r.l_f_error_mean, r.l_f_error_max, r.rho_hat_error_mean,
                       r.rho_hat_error_max, r.n_estimate_mean, r.n_estimate_min, r.n_estimate_max, r.graph_components}) {
        out += ',';
        put(out, v);
      }
    out += '\n';
  }
  return out;
}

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

void MetricsTotals::add(const MetricsRow& row, double amd_from) {
  ++rows;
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

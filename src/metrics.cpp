#include "metrics.hpp"

#include <charconv>
#include <cmath>

namespace tubeswarm {

const char* const kMetricsColumns =
    "t,in_tube,exited,amd,min_robot_distance,min_wall_distance,density_l2_error,"
    "contacts_robot_robot,contacts_robot_wall";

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
  return std::string(kMetricsColumns) + '\n' + metrics_csv_rows(rows);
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
    out += ',' + std::to_string(r.contacts_robot_robot) + ',' + std::to_string(r.contacts_robot_wall) + '\n';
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
  if (row.t >= amd_from && std::isfinite(row.amd)) {
    amd_sum += row.amd;
    ++amd_rows;
  }
}

double MetricsTotals::amd_mean() const { return amd_rows > 0 ? amd_sum / static_cast<double>(amd_rows) : NAN; }

}  // namespace tubeswarm

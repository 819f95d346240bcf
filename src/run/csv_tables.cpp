#include "run/csv_tables.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "engine/state.hpp"

namespace tubeswarm {

const char* const kMetricsColumns =
    "t,in_tube,exited,amd,min_robot_distance,min_wall_distance,density_l2_error,"
    "contacts_robot_robot,contacts_robot_wall,exit_rate,filtered,filter_change_max,filter_infeasible";
const char* const kEstimateColumns =
    "l_b_error_mean,l_b_error_max,l_f_error_mean,l_f_error_max,rho_hat_error_mean,rho_hat_error_max,"
    "n_estimate_mean,n_estimate_min,n_estimate_max,graph_components";

std::string metrics_columns(bool estimates, size_t sections, bool inflow) {
  std::string columns = estimates ? std::string(kMetricsColumns) + ',' + kEstimateColumns : std::string(kMetricsColumns);
  if (inflow) columns += ",waiting,entered";
  for (size_t k = 1; k <= sections; ++k)  // output.sections, in their order
    columns += ",flux_" + std::to_string(k) + ",density_" + std::to_string(k) + ",speed_" + std::to_string(k);
  return columns;
}

std::string metrics_columns(const State& state) {
  return metrics_columns(state.controller_needs.estimates, state.section_counts.crossings.size(), state.inflow.on);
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
  const bool any = !rows.empty();
  return metrics_columns(any && rows.front().estimates, any ? rows.front().sections.size() : 0,
                         any && rows.front().inflow) +
         '\n' + metrics_csv_rows(rows);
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
    if (r.inflow) out += ',' + std::to_string(r.waiting) + ',' + std::to_string(r.entered);
    for (const SectionMeasure& m : r.sections) {
      for (double v : {m.flux, m.density, m.speed}) {
        out += ',';
        put(out, v);
      }
    }
    out += '\n';
  }
  return out;
}

const char* const kContactColumns = "t,step,event,kind,robot,other,wall_side,wall_segment,x,y,depth,impulse";

std::string contacts_csv(const std::vector<ContactEvent>& events) {
  return std::string(kContactColumns) + '\n' + contacts_csv_rows(events);
}

std::string contacts_csv_rows(const std::vector<ContactEvent>& events) {
  std::string out;
  for (const ContactEvent& e : events) {
    append_number(out, e.time);
    out += ',' + std::to_string(e.step) + (e.phase == ContactPhase::Begin ? ",begin," : ",end,");
    out += e.kind == ContactKind::RobotRobot ? "robot_robot," : "robot_wall,";
    out += std::to_string(e.a) + ',' + (e.b >= 0 ? std::to_string(e.b) : "") + ',';
    out += e.wall_side == 0 ? "upper," : e.wall_side == 1 ? "lower," : e.wall_side == 2 ? "arena," : ",";
    out += (e.wall_segment >= 0 ? std::to_string(e.wall_segment) : "") + ',';
    for (double v : {e.where.x(), e.where.y(), e.depth}) {
      append_number(out, v);
      out += ',';
    }
    append_number(out, e.impulse);
    out += '\n';
  }
  return out;
}

const char* const kViolationColumns = "kind,level,robot,other,start,end,start_step,end_step,worst,bound,worst_t,x,y";
const char* const kStallColumns = "robot,since,until,x,y,l";

std::string violations_csv(const std::vector<EnvelopeEvent>& events) {
  return std::string(kViolationColumns) + '\n' + violations_csv_rows(events);
}

std::string stalls_csv(const std::vector<Stall>& stalls) { return std::string(kStallColumns) + '\n' + stalls_csv_rows(stalls); }

std::string violations_csv_rows(const std::vector<EnvelopeEvent>& events) {
  std::string out;
  for (const EnvelopeEvent& e : events) {
    out += std::string(to_string(e.kind)) + (e.breach() ? ",breach," : ",near_miss,");
    out += std::to_string(e.a) + ',' + (e.b >= 0 ? std::to_string(e.b) : "") + ',';
    append_number(out, e.start);
    out += ',';
    append_number(out, e.end);
    out += ',' + std::to_string(e.start_step) + ',' + std::to_string(e.end_step) + ',';
    for (double v : {e.worst, e.bound, e.worst_time, e.where.x()}) {
      append_number(out, v);
      out += ',';
    }
    append_number(out, e.where.y());
    out += '\n';
  }
  return out;
}

std::string stalls_csv_rows(const std::vector<Stall>& stalls) {
  std::string out;
  for (const Stall& s : stalls) {
    out += std::to_string(s.robot) + ',';
    for (double v : {s.since, s.until, s.where.x(), s.where.y()}) {
      append_number(out, v);  // until: nan while still stalled
      out += ',';
    }
    append_number(out, s.l);
    out += '\n';
  }
  return out;
}

}  // namespace tubeswarm

#include "sweep/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sweep/statistics.hpp"

namespace tubeswarm {

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// A number as CSV text: the shortest that reads back the same, empty for NaN.
std::string number(double v) {
  if (std::isnan(v)) return "";
  return nlohmann::json(v).dump();
}

// Every field of a summary as column -> text: objects flattened with dots, lists of numbers or text joined
// by spaces; lists of objects (the longest stalls, say) stay in the run's summary.json.
void flatten(const nlohmann::json& j, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (j.is_array()) {
    std::string joined;
    for (const nlohmann::json& item : j) {
      if (item.is_structured()) return;
      joined += (joined.empty() ? "" : " ") + (item.is_string() ? item.get<std::string>() : item.dump());
    }
    out.emplace_back(prefix, joined);
  } else if (j.is_string()) {
    out.emplace_back(prefix, j.get<std::string>());
  } else if (j.is_null()) {
    out.emplace_back(prefix, "");
  } else {
    out.emplace_back(prefix, j.dump());
  }
}

std::optional<nlohmann::json> read_summary(const std::string& dir, const std::string& id) {
  std::ifstream in(dir + "/runs/" + id + "/summary.json");
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

double field(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

// The metrics of one run, in point_metrics() order.
std::vector<double> run_metrics(const nlohmann::json& s) {
  const nlohmann::json& times = s.value("exit_times", nlohmann::json::array());
  const double first = times.is_array() && !times.empty() && times[0].is_number() ? times[0].get<double>() : kNaN;
  const nlohmann::json& t = s.value("throughput", nlohmann::json::object());
  // A time not reached is NaN: left out of its mean, counted by the makespan median as later than any.
  return {field(s, "exited"),          first,
          field(s, "amd_mean"),        field(s, "min_robot_distance"),
          field(s, "min_wall_distance"), field(s, "density_l2_error_final"),
          field(t, "time_to_50"),      field(t, "time_to_90"),
          field(t, "makespan"),        field(t, "mean_exit_time"),
          field(t, "exit_rate_mean")};
}

constexpr size_t kTimeTo50 = 6, kTimeTo90 = 7, kMakespan = 8;  // their places in point_metrics()

// The median with the runs that never reached the value counted as later than every run that did: NaN
// when half or more never reached it.
double median_reached(std::vector<double> v) {
  if (v.empty()) return kNaN;
  for (double& x : v)
    if (std::isnan(x)) x = std::numeric_limits<double>::infinity();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  const double m = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return std::isfinite(m) ? m : kNaN;
}

long contacts(const nlohmann::json& s) {
  const nlohmann::json& c = s.value("contacts", nlohmann::json::object());
  return c.value("robot_robot", 0L) + c.value("robot_wall", 0L);
}

// A point's value of each swept field ("" where it keeps the scene's own).
std::vector<std::string> point_values(const SweepSpec& spec, const SweepPoint& p) {
  std::vector<std::string> row;
  for (const std::string& name : spec.parameters()) {
    std::string v;
    for (const SweepValue& sv : p.values)
      if (sv.path == name) v = sv.value;
    row.push_back(v);
  }
  return row;
}

}  // namespace

const std::vector<PointMetric>& point_metrics() {
  static const std::vector<PointMetric> metrics = {
      {"exits", "robots exited"},
      {"first_exit_time", "first exit time [s]"},
      {"amd_mean", "AMD mean"},
      {"min_robot_distance", "minimum robot distance [m]"},
      {"min_wall_distance", "minimum wall distance [m]"},
      {"density_error", "final density L2 error"},
      {"time_to_50", "time to 50 % exited [s]"},
      {"time_to_90", "time to 90 % exited [s]"},
      {"makespan", "time to 100 % exited (makespan) [s]"},
      {"mean_exit_time", "mean exit time [s]"},
      {"exit_rate", "exit rate over the run [robots/s]"},
  };
  return metrics;
}

SweepTables sweep_tables(const std::string& dir, const SweepSpec& spec, const SweepPlan& plan,
                         const std::vector<RunOutcomeRow>& outcomes) {
  SweepTables tables;
  const std::vector<std::string> parameters = spec.parameters();

  // runs.csv: the columns are the union of the summaries' fields, in the order they first appear.
  std::vector<std::vector<std::pair<std::string, std::string>>> fields(plan.runs.size());
  std::vector<std::optional<nlohmann::json>> summaries(plan.runs.size());
  const std::vector<std::string> fixed = {"run", "point", "repetition", "seed", "status", "exit", "error"};
  std::vector<std::string> columns;
  std::map<std::string, size_t> column_index;
  for (size_t k = 0; k < plan.runs.size(); ++k) {
    if (outcomes[k].status != "done") continue;
    summaries[k] = read_summary(dir, plan.runs[k].id);
    if (!summaries[k]) continue;
    flatten(*summaries[k], "", fields[k]);
    for (auto& [name, value] : fields[k]) {  // summary.json's seed (and any other name the table has) apart
      const bool taken = std::find(fixed.begin(), fixed.end(), name) != fixed.end() ||
                         std::find(parameters.begin(), parameters.end(), name) != parameters.end();
      if (taken) name = "summary." + name;
    }
    for (const auto& [name, value] : fields[k])
      if (column_index.emplace(name, columns.size()).second) columns.push_back(name);
  }
  std::ostringstream runs;
  runs << "run,point,repetition,seed";
  for (const std::string& p : parameters) runs << "," << csv_field(p);
  runs << ",status,exit,error";  // the names in `fixed`
  for (const std::string& c : columns) runs << "," << csv_field(c);
  runs << "\n";
  for (size_t k = 0; k < plan.runs.size(); ++k) {
    const SweepRun& r = plan.runs[k];
    runs << r.id << "," << plan.points[static_cast<size_t>(r.point)].id << "," << r.repetition << "," << r.seed;
    for (const std::string& v : point_values(spec, plan.points[static_cast<size_t>(r.point)])) runs << "," << csv_field(v);
    runs << "," << outcomes[k].status << "," << outcomes[k].exit << "," << csv_field(outcomes[k].error);
    std::vector<std::string> row(columns.size());
    for (const auto& [name, value] : fields[k]) row[column_index.at(name)] = value;
    for (const std::string& v : row) runs << "," << csv_field(v);
    runs << "\n";
  }
  tables.runs_csv = runs.str();

  // points.csv
  std::ostringstream points;
  points << "point";
  for (const std::string& p : parameters) points << "," << csv_field(p);
  points << ",runs,done,failed";
  for (const PointMetric& m : point_metrics())
    for (const char* part : {"_n", "_mean", "_sd", "_ci95_lo", "_ci95_hi"}) points << "," << m.name << part;
  points << ",contact_runs,p_contact,p_contact_ci95_lo,p_contact_ci95_hi,time_to_50_median,time_to_90_median,"
            "makespan_reached,makespan_median\n";
  for (const SweepPoint& p : plan.points) {
    long planned = 0, done = 0, failed = 0, touched = 0;
    std::vector<std::vector<double>> values(point_metrics().size());
    std::string worst;
    double worst_exits = 0.0, worst_distance = 0.0;
    for (size_t k = 0; k < plan.runs.size(); ++k) {
      if (plan.runs[k].point != p.index) continue;
      ++planned;
      if (outcomes[k].status == "failed") ++failed;
      if (!summaries[k]) continue;
      ++done;
      const std::vector<double> m = run_metrics(*summaries[k]);
      for (size_t i = 0; i < m.size(); ++i) values[i].push_back(m[i]);
      touched += contacts(*summaries[k]) > 0 ? 1 : 0;
      // The worst run: fewest exits, then the smallest minimum robot distance (the first of equals).
      if (worst.empty() || m[0] < worst_exits || (m[0] == worst_exits && m[3] < worst_distance)) {
        worst = plan.runs[k].id;
        worst_exits = m[0];
        worst_distance = m[3];
      }
    }
    tables.worst.push_back(worst);
    PointStats stats{planned, done, failed, {}, wilson(touched, done)};
    points << p.id;
    for (const std::string& v : point_values(spec, p)) points << "," << csv_field(v);
    points << "," << planned << "," << done << "," << failed;
    for (const std::vector<double>& v : values) {
      const SampleSummary s = summarize(v);
      stats.metrics.push_back(s);
      points << "," << s.n << "," << number(s.mean) << "," << number(s.sd) << "," << number(s.lo) << "," << number(s.hi);
    }
    const Proportion& c = stats.contact;
    stats.time_to_50_median = median_reached(values[kTimeTo50]);
    stats.time_to_90_median = median_reached(values[kTimeTo90]);
    stats.makespan_median = median_reached(values[kMakespan]);
    points << "," << touched << "," << number(c.p) << "," << number(c.lo) << "," << number(c.hi) << ","
           << number(stats.time_to_50_median) << "," << number(stats.time_to_90_median) << ","
           << stats.metrics[kMakespan].n << "," << number(stats.makespan_median) << "\n";
    tables.points.push_back(std::move(stats));
  }
  tables.points_csv = points.str();
  return tables;
}

std::string sweep_report(const SweepSpec& spec, const SweepPlan& plan, const std::vector<RunOutcomeRow>& outcomes,
                         const SweepTables& tables, const std::vector<std::string>& plots, const std::string& command) {
  std::ostringstream md;
  long done = 0, failed = 0;
  for (const RunOutcomeRow& o : outcomes) {
    done += o.status == "done";
    failed += o.status == "failed";
  }
  md << "# Sweep report: " << spec.file << "\n\n"
     << "Scene `" << spec.scene << "`; " << plan.points.size() << " points x " << spec.repetitions
     << " repetitions = " << plan.runs.size() << " runs (" << done << " done, " << failed << " failed, "
     << plan.runs.size() - static_cast<size_t>(done + failed) << " not finished). Spec seed " << spec.seed
     << ", spec digest " << plan.spec_digest << ".\n\n";
  if (!spec.set.empty()) {
    md << "Fixed for every run:";
    for (const SweepValue& v : spec.set) md << " `" << v.path << " = " << v.value << "`";
    md << ".\n\n";
  }
  md << "Made by `" << command << "`. Each cell is the mean over the point's done runs with its 95 % interval "
     << "(Student's t), but the times to 50 % and 100 % exited: their medians, with the runs that never reached "
     << "them counted as later than all (- when half or more never did); P(contact) is the share of runs with any robot-robot or robot-wall contact, with Wilson's "
     << "95 % interval. All figures: `points.csv`; every run: `runs.csv`.\n\n";

  auto fixed = [](double v, int digits) {
    if (std::isnan(v)) return std::string("-");
    char out[32];
    std::snprintf(out, sizeof out, "%.*f", digits, v);
    return std::string(out);
  };
  auto cell = [&](const SampleSummary& s, int digits) {
    std::string text = fixed(s.mean, digits);
    if (!std::isnan(s.lo)) text += " [" + fixed(s.lo, digits) + ", " + fixed(s.hi, digits) + "]";
    return text;
  };
  const std::vector<std::string> parameters = spec.parameters();
  md << "| point |";
  for (const std::string& p : parameters) md << " " << p << " |";
  md << " done | exits | time to 50 %, median [s] | makespan, median [s] | AMD mean | min robot distance [m] | min wall distance [m] | density error | P(contact) |\n|---|";
  for (size_t k = 0; k < parameters.size(); ++k) md << "---|";
  md << "---|---|---|---|---|---|---|---|---|\n";
  for (size_t k = 0; k < plan.points.size(); ++k) {
    const PointStats& s = tables.points[k];
    md << "| " << plan.points[k].id << " |";
    for (const std::string& v : point_values(spec, plan.points[k])) md << " " << (v.empty() ? "(scene)" : v) << " |";
    md << " " << s.done << "/" << s.runs << " | " << cell(s.metrics[0], 2) << " | " << fixed(s.time_to_50_median, 2)
       << " (" << s.metrics[kTimeTo50].n << " reached) | " << fixed(s.makespan_median, 2) << " ("
       << s.metrics[kMakespan].n << " reached) | " << cell(s.metrics[2], 3) << " | "
       << cell(s.metrics[3], 3) << " | " << cell(s.metrics[4], 3) << " | " << cell(s.metrics[5], 4) << " | "
       << fixed(s.contact.p, 2);
    if (!std::isnan(s.contact.lo)) md << " [" << fixed(s.contact.lo, 2) << ", " << fixed(s.contact.hi, 2) << "]";
    md << " |\n";
  }
  md << "\n";
  if (failed > 0) {
    md << "## Failed runs\n\n";
    for (size_t k = 0; k < plan.runs.size(); ++k)
      if (outcomes[k].status == "failed")
        md << "- `" << plan.runs[k].id << "` (exit " << outcomes[k].exit << "): " << outcomes[k].error << "\n";
    md << "\n";
  }
  if (!plots.empty()) {
    md << "## Plots\n\n";
    for (const std::string& p : plots) md << "![" << p << "](plots/" << p << ")\n\n";
  }
  return md.str();
}

}  // namespace tubeswarm

// Shared helpers of the sweep tests: small specs on the paper's scene, and the tables compared without
// what differs from one execution to the next (wall times, hosts).
#pragma once

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace tubeswarm::test {

// A spec of 2 x 2 points x 3 repetitions on the paper's scene, its runs `duration` seconds long.
inline std::string small_spec(const std::filesystem::path& dir, double duration = 2.0, const std::string& extra = "") {
  std::ostringstream s;
  s << "scene: " << source_path("scenes/paper_narrow.yaml") << "\n"
    << "set: {simulation.duration: " << duration << "}\n"
    << "grid:\n  controller.k4: [0, 4]\n  controller.h: [1, 2]\n"
    << "repetitions: 3\nseed: 7\n" << extra;
  return write_file(dir / "spec.yaml", s.str());
}

// A CSV's rows as cells (no quoted commas in what these tests compare).
inline std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// runs.csv without its wall_seconds column: what must be the same whatever ran it.
inline std::string runs_without_wall_times(const std::filesystem::path& sweep) {
  const auto rows = csv_rows(read_file(sweep / "runs.csv"));
  std::ostringstream out;
  if (rows.empty()) return "";
  size_t wall = rows[0].size();
  for (size_t k = 0; k < rows[0].size(); ++k)
    if (rows[0][k] == "wall_seconds") wall = k;
  for (const auto& r : rows) {
    for (size_t k = 0; k < r.size(); ++k)
      if (k != wall) out << r[k] << ",";
    out << "\n";
  }
  return out.str();
}

}  // namespace tubeswarm::test

// Run-loop observers made of a test's lambdas (run.hpp).
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "run/run.hpp"

namespace tubeswarm::test {

// Calls `before` with the first take's state before each round of steps; its false stops the run.
class BeforeEachStep : public RunObserver {
 public:
  explicit BeforeEachStep(std::function<bool(State&)> before) : before_(std::move(before)) {}
  bool keep_going(std::vector<Take>& takes) override { return before_(takes.front().state); }

 private:
  std::function<bool(State&)> before_;
};

// Keeps the metrics rows of one take as the run records them: what metrics.csv gets, in memory.
class RowLog : public RunObserver {
 public:
  explicit RowLog(size_t take = 0) : take_(take) {}
  void recorded(size_t take, const MetricsRow& row) override {
    if (take == take_) rows.push_back(row);
  }
  std::vector<MetricsRow> rows;

 private:
  size_t take_;
};

}  // namespace tubeswarm::test

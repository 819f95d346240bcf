// Run-loop observers made of a test's lambdas (run.hpp).
#pragma once

#include <functional>
#include <utility>

#include "run.hpp"

namespace tubeswarm::test {

// Calls `before` with the first take's state before each round of steps; its false stops the run.
class BeforeEachStep : public RunObserver {
 public:
  explicit BeforeEachStep(std::function<bool(State&)> before) : before_(std::move(before)) {}
  bool keep_going(std::vector<Take>& takes) override { return before_(takes.front().state); }

 private:
  std::function<bool(State&)> before_;
};

}  // namespace tubeswarm::test

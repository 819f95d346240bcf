// What the robots of the decentralized controller tell each other (docs/decentralized.md): each keeps, for
// every robot of the swarm, the freshest report it has heard of it (that robot's l and the step it was
// measured), and sends its whole table to the robots within comm_radius every step. Keeping the freshest
// report is max-consensus on the reports' steps; l_b and l_f are then the min and max of the fresh reports'
// l (min/max consensus that forgets robots that left or went out of reach after report_lifetime, which plain
// min/max consensus cannot). A robot that leaves the tube sends one last report saying so.
// Messages take hop_steps steps per hop (0: they cross the whole connected component within the step) and
// each, one way, is lost with probability message_loss, drawn from (seed, step, sender, receiver) alone:
// the same losses on any thread count and in any order of evaluation.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "base/geometry.hpp"
#include "base/neighbors.hpp"

namespace tubeswarm {

struct Report {
  double l = 0.0;     // [m] the robot's l when it reported
  int step = -1;      // the step it was measured (-1: never heard of)
  int left = 0;       // 1: the robot has left the tube
};

struct ConsensusParams {
  double comm_radius = 0.0;  // [m]
  int hop_steps = 1;
  double message_loss = 0.0;
  int lifetime_steps = 50;   // a report older than this many steps is forgotten
  std::uint64_t seed = 0;
};

// Bytes the tables of `robots` robots take with `hop_steps` steps of messages in flight (the scene loader
// bounds it).
double consensus_bytes(double robots, int hop_steps);

// The connected components of the graph over `nodes` (indices below n) with the edges `links`.
int connected_components(int n, const std::vector<int>& nodes, const std::vector<std::pair<int, int>>& links);

class ReportConsensus {
 public:
  ReportConsensus(int robots, const ConsensusParams& params);

  // One step's exchange. `active` are the robots in the tube (increasing index) at positions pos.col(i)
  // with coordinates l[i]; robots that were active the step before and are not now send their farewell from
  // pos.col(i), their last position. link(i, j), i < j, is called for each pair of robots in the tube
  // within comm_radius of each other.
  void exchange(long step, const Eigen::Matrix2Xd& pos, const std::vector<int>& active, const std::vector<double>& l,
                const std::function<void(int, int)>& link);

  // Robot i's fresh reports: the l of each robot it believes is in the tube, into `out` (its own included).
  void believed_l(int i, long step, std::vector<double>& out) const;

  // Every message sent so far and those lost (for the metrics' sake and the tests).
  long messages_sent() const { return sent_; }
  long messages_lost() const { return lost_; }

 private:
  Report* table(int i) { return &tables_[static_cast<size_t>(i) * n_]; }
  const Report* table(int i) const { return &tables_[static_cast<size_t>(i) * n_]; }
  bool lost(long step, int from, int to) const;
  // Merges `from` (a table of n_ reports) into robot i's: true if anything changed.
  bool merge(int i, const Report* from);

  int n_;
  ConsensusParams p_;
  std::vector<Report> tables_;          // n x n, row i robot i's table
  std::vector<Report> in_flight_;       // hop_steps x n x n: the tables sent at each of the last hop_steps steps
  std::vector<std::vector<std::pair<int, int>>> delivered_;  // per slot: (receiver, sender) of messages not lost
  std::vector<int> previous_active_;
  std::vector<int> senders_;            // this step's: active robots and farewells
  std::vector<char> in_tube_;           // this step's, per robot
  std::vector<std::pair<int, int>> sent_now_;  // this step's messages not lost: (receiver, sender)
  std::vector<long> slot_step_;        // the step each slot of in_flight_ was sent at (-1: none)
  NeighborGrid grid_;
  long sent_ = 0, lost_ = 0;
};

}  // namespace tubeswarm

#include "engine/consensus.hpp"

#include <algorithm>

#include "base/splitmix.hpp"

namespace tubeswarm {

int connected_components(int n, const std::vector<int>& nodes, const std::vector<std::pair<int, int>>& links) {
  std::vector<int> parent(static_cast<size_t>(n));
  for (int v : nodes) parent[v] = v;
  auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];  // path halving
    return v;
  };
  int components = static_cast<int>(nodes.size());
  for (auto [a, b] : links) {
    const int ra = root(a), rb = root(b);
    if (ra == rb) continue;
    parent[std::max(ra, rb)] = std::min(ra, rb);
    --components;
  }
  return components;
}

double consensus_bytes(double robots, int hop_steps) {
  return static_cast<double>(sizeof(Report)) * robots * robots * (1.0 + hop_steps);
}

ReportConsensus::ReportConsensus(int robots, const ConsensusParams& params)
    : n_(robots), p_(params), tables_(static_cast<size_t>(robots) * robots) {
  const size_t slots = static_cast<size_t>(std::max(0, p_.hop_steps));
  in_flight_.resize(slots * tables_.size());
  delivered_.resize(slots);
  slot_step_.assign(slots, -1);
}

bool ReportConsensus::lost(long step, int from, int to) const {
  if (p_.message_loss <= 0.0) return false;
  std::uint64_t x = splitmix64(p_.seed ^ 0x636f6e73656e7375ull);  // "consensu": a stream of its own
  x = splitmix64(x ^ static_cast<std::uint64_t>(step));
  x = splitmix64(x ^ (static_cast<std::uint64_t>(from) << 32 | static_cast<std::uint32_t>(to)));
  return static_cast<double>(x >> 11) * 0x1.0p-53 < p_.message_loss;  // a uniform double in [0, 1)
}

bool ReportConsensus::merge(int i, const Report* from) {
  Report* mine = table(i);
  bool changed = false;
  for (int m = 0; m < n_; ++m)
    if (from[m].step > mine[m].step) {  // the freshest report wins (max-consensus on its step)
      mine[m] = from[m];
      changed = true;
    }
  return changed;
}

void ReportConsensus::exchange(long step, const Eigen::Matrix2Xd& pos, const std::vector<int>& active,
                               const std::vector<double>& l, const std::function<void(int, int)>& link) {
  const int k = static_cast<int>(step);
  for (int i : active) table(i)[i] = {l[i], k, 0};
  // Senders: the robots in the tube and the farewells of those that left since the step before.
  senders_.clear();
  std::set_union(active.begin(), active.end(), previous_active_.begin(), previous_active_.end(),
                 std::back_inserter(senders_));
  std::vector<char>& in_tube = in_tube_;
  in_tube.assign(static_cast<size_t>(n_), 0);
  for (int i : active) in_tube[i] = 1;
  for (int d : senders_)
    if (!in_tube[d]) table(d)[d] = {table(d)[d].l, k, 1};
  previous_active_ = active;

  // Messages sent hop_steps steps ago arrive, before this step's are sent on.
  const int hops = p_.hop_steps;
  const size_t slot = hops > 0 ? static_cast<size_t>(step % hops) : 0;
  const size_t size = static_cast<size_t>(n_) * n_;
  if (hops > 0 && slot_step_[slot] == step - hops)
    for (auto [to, from] : delivered_[slot])
      if (in_tube[to]) merge(to, &in_flight_[slot * size + static_cast<size_t>(from) * n_]);

  // This step's messages: every sender to every robot in the tube within comm_radius, each way lost apart.
  std::vector<std::pair<int, int>>& sent = sent_now_;
  sent.clear();
  const double r = p_.comm_radius;
  grid_.build(pos, senders_, r);
  for (int i : senders_)
    grid_.for_each_within(i, r, [&](int j, double d) {
      if (d > r) return;
      if (in_tube[j]) {
        ++sent_;
        if (lost(step, i, j)) ++lost_;
        else sent.emplace_back(j, i);
      }
      if (j > i && in_tube[i] && in_tube[j]) link(i, j);
    });
  if (hops == 0) {
    // Flood within the step: repeat until nothing changes (at most the component's diameter passes).
    for (bool changed = true; changed;) {
      changed = false;
      for (auto [to, from] : sent) changed |= merge(to, table(from));
    }
    return;
  }
  for (int i : senders_)
    std::copy_n(table(i), n_, &in_flight_[slot * size + static_cast<size_t>(i) * n_]);
  delivered_[slot].swap(sent);  // the slot's old list, its capacity kept, becomes next step's scratch
  slot_step_[slot] = step;
}

void ReportConsensus::believed_l(int i, long step, std::vector<double>& out) const {
  out.clear();
  const Report* mine = table(i);
  for (int m = 0; m < n_; ++m) {
    const Report& r = mine[m];
    if (r.step >= 0 && !r.left && step - r.step <= p_.lifetime_steps) out.push_back(r.l);
  }
}

}  // namespace tubeswarm

// The non-terminal boundary dT' of the tube, the wall curves p_u and p_d, sampled as polylines: the
// vertices of Box2D's chain shapes and the geometry of Euclidean wall distances.
#pragma once

#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "tube/tube.hpp"

namespace tubeswarm {

class Walls {
 public:
  Walls() = default;
  explicit Walls(const Tube& tube);

  const std::vector<Vec2>& upper() const { return upper_; }  // p_u, increasing l
  const std::vector<Vec2>& lower() const { return lower_; }  // p_d, increasing l
  const std::vector<double>& upper_l() const { return upper_l_; }  // [m] the l of each vertex of upper()
  const std::vector<double>& lower_l() const { return lower_l_; }
  bool closed() const { return closed_; }

  enum class Side { Upper, Lower };
  // The nearest point of one wall polyline to p, if it is nearer than `limit`.
  struct Nearest {
    double distance = INFINITY;  // [m]
    Vec2 point = Vec2::Zero();   // [m] on the wall
    int segment = -1;            // index of the polyline edge, from the wall's first vertex
  };
  // Euclidean distance from p to the nearest point of either wall curve [m], or `limit` if that is
  // nearer (the search stops there).
  double distance(const Vec2& p, double limit = INFINITY) const;
  // The nearest point of the given wall within `limit` (finite) of p; distance infinite if none is.
  Nearest nearest(const Vec2& p, Side side, double limit) const;
  // The nearest point of each wall edge (of p_u or p_d, not C(0) or C(L)) within `limit` of p, each edge
  // once, in the order of the edges: what the safety filter bounds (safety_filter.hpp).
  struct Piece {
    Vec2 point = Vec2::Zero();  // [m] on the edge
    double distance = 0.0;      // [m] from p
    int segment = -1;           // the edge, among all of them
  };
  void pieces_within(const Vec2& p, double limit, std::vector<Piece>& out) const;
  // The l of two non-adjacent pieces of the tube's boundary that cross, if any.
  std::optional<std::pair<double, double>> first_self_intersection() const;

 private:
  struct Segment {
    Vec2 a, b;
    double l;    // [m] cross-section the segment starts at
    int loop;    // which closed boundary loop it belongs to
    int index;   // position along that loop
    int side;    // 0: p_u, 1: p_d, -1: C(0) or C(L), which are not walls
    int edge;    // index of the edge along its wall, from the wall's first vertex (increasing l)
  };
  // Visits every segment in a grid cell that meets the square of half-side `limit` around p.
  template <class Visit>
  void for_segments_near(const Vec2& p, double limit, Visit&& visit) const;
  void add_loop(const std::vector<Vec2>& points, const std::vector<double>& l, int loop,
                const std::vector<int>& side);
  void build_grid();
  bool adjacent(const Segment& s, const Segment& t) const;
  std::pair<int, int> cell_of(const Vec2& p) const;

  std::vector<Vec2> upper_, lower_;
  std::vector<double> upper_l_, lower_l_;
  bool closed_ = false;
  std::vector<Segment> segments_;
  std::vector<int> loop_size_;
  // Uniform grid over the segments' bounding box, compressed rows: cell c holds
  // cell_items_[cell_start_[c] .. cell_start_[c + 1]).
  Vec2 origin_ = Vec2::Zero();
  double cell_ = 1.0;  // [m]
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_, cell_items_;
};

}  // namespace tubeswarm

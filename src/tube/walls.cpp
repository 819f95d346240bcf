#include "tube/walls.hpp"

#include <algorithm>
#include <cmath>

namespace tubeswarm {

namespace {

constexpr double kWallStep = 0.01;            // [m] l spacing of the fine wall samples
constexpr double kChordTolerance = 1e-4;      // [m] the polyline stays this close to the wall curve
constexpr double kMaxEdge = 1.0;              // [m] longest polyline edge
constexpr double kMinVertexSpacing = 0.01;    // [m] closer vertices are merged (Box2D needs > 0.005)
constexpr double kMinCell = 0.05;             // [m] smallest grid cell
constexpr double kSegmentsPerCell = 4.0;      // grid density target
// Skipping slack relative to the coordinates at hand: rounding moves a computed distance by a few units in
// the last place of the coordinates (2.2e-16 of them each), far below this.
constexpr double kSkipSlack = 1e-9;

// Squared distance from p to the box [lo, hi]: no point of a segment inside it is nearer.
double box_distance2(const Vec2& p, const Vec2& lo, const Vec2& hi) {
  const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
  const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
  return dx * dx + dy * dy;
}

Vec2 closest_on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) { return (p - closest_on_segment(p, a, b)).norm(); }

double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross(b - a, c - a); }

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 == 0.0 && o2 == 0.0) {  // collinear: overlapping projections
    const Vec2 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    return !(c.cwiseMax(d).x() < lo.x() || c.cwiseMin(d).x() > hi.x() || c.cwiseMax(d).y() < lo.y() ||
             c.cwiseMin(d).y() > hi.y());
  }
  return ((o1 <= 0.0 && o2 >= 0.0) || (o1 >= 0.0 && o2 <= 0.0)) &&
         ((o3 <= 0.0 && o4 >= 0.0) || (o3 >= 0.0 && o4 <= 0.0));
}

// A wall curve's fine samples as a polyline: greedy simplification, each edge as long as every fine sample
// it skips stays within kChordTolerance of it.
void simplify_wall(const Tube& tube, const std::vector<double>& l, const std::vector<Vec2>& fine,
                   std::vector<Vec2>& points, std::vector<double>& ls) {
  size_t a = 0;
  points.push_back(fine[0]);
  ls.push_back(l[0]);
  while (a + 1 < fine.size()) {
    size_t b = a + 1;
    while (b + 1 < fine.size() && (fine[b + 1] - fine[a]).norm() <= kMaxEdge) {
      bool fits = true;
      for (size_t k = a + 1; k <= b && fits; ++k) fits = segment_distance(fine[k], fine[a], fine[b + 1]) <= kChordTolerance;
      if (!fits) break;
      ++b;
    }
    if ((fine[b] - points.back()).norm() >= kMinVertexSpacing || b + 1 == fine.size()) {
      points.push_back(fine[b]);
      ls.push_back(l[b]);
    }
    a = b;
  }
  if (tube.closed()) {  // l = L is l = 0 again
    points.pop_back();
    ls.pop_back();
  }
}

}  // namespace

Walls::Walls(const Tube& tube) : closed_(tube.closed()) {
  std::vector<double>& lu = upper_l_;
  std::vector<double>& ld = lower_l_;
  const std::vector<double> l = tube.samples(kWallStep);
  std::vector<Vec2> fine_upper(l.size()), fine_lower(l.size());
  for (size_t k = 0; k < l.size(); ++k) {
    const Tube::SectionEnds ends = tube.section_ends(l[k]);  // both walls from one frame
    fine_upper[k] = ends.upper;
    fine_lower[k] = ends.lower;
  }
  simplify_wall(tube, l, fine_upper, upper_, lu);
  simplify_wall(tube, l, fine_lower, lower_, ld);
  if (closed_) {
    add_loop(upper_, lu, 0, std::vector<int>(upper_.size(), 0));
    add_loop(lower_, ld, 1, std::vector<int>(lower_.size(), 1));
  } else {
    // One closed boundary: p_u forward, C(L), p_d backward, C(0).
    std::vector<Vec2> ring(upper_);
    std::vector<double> l(lu);
    for (size_t k = lower_.size(); k-- > 0;) {
      ring.push_back(lower_[k]);
      l.push_back(ld[k]);
    }
    // Segment k runs from ring[k] to ring[k + 1]: the two that close the ring are C(L) and C(0).
    std::vector<int> side(ring.size(), 1);
    std::fill(side.begin(), side.begin() + static_cast<long>(upper_.size()), 0);
    side[upper_.size() - 1] = -1;
    side.back() = -1;
    add_loop(ring, l, 0, side);
  }
  build_grid();
}

void Walls::add_loop(const std::vector<Vec2>& points, const std::vector<double>& l, int loop,
                     const std::vector<int>& side) {
  const int n = static_cast<int>(points.size());
  for (int k = 0; k < n; ++k) {
    // Edge index along the wall in increasing l; p_d runs backwards on the open tube's ring (after p_u's
    // edges and C(L)), so its edge k of the ring is edge n - 2 - k of p_d.
    const int edge = closed_ || side[k] == 0 ? k : side[k] == 1 ? n - 2 - k : -1;
    segments_.push_back({points[k], points[(k + 1) % n], l[k], loop, k, side[k], edge});
  }
  loop_size_.push_back(n);
}

std::pair<int, int> Walls::cell_of(const Vec2& p) const {
  return {std::clamp(static_cast<int>(std::floor((p.x() - origin_.x()) / cell_)), 0, nx_ - 1),
          std::clamp(static_cast<int>(std::floor((p.y() - origin_.y()) / cell_)), 0, ny_ - 1)};
}

void Walls::build_grid() {
  Vec2 lo = segments_.front().a, hi = lo;
  for (const Segment& s : segments_) {
    lo = lo.cwiseMin(s.a).cwiseMin(s.b);
    hi = hi.cwiseMax(s.a).cwiseMax(s.b);
  }
  const Vec2 size = (hi - lo).cwiseMax(kMinCell);
  cell_ = std::max(kMinCell, std::sqrt(size.x() * size.y() * kSegmentsPerCell / segments_.size()));
  origin_ = lo;
  nx_ = static_cast<int>(std::ceil(size.x() / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil(size.y() / cell_)) + 1;
  // Count, then fill: each segment goes into every cell of its bounding box.
  cell_start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
  auto for_cells = [&](const Segment& s, auto&& visit) {
    const auto [x0, y0] = cell_of(s.a.cwiseMin(s.b));
    const auto [x1, y1] = cell_of(s.a.cwiseMax(s.b));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) visit(static_cast<size_t>(y) * nx_ + x);
  };
  for (const Segment& s : segments_) for_cells(s, [&](size_t c) { ++cell_start_[c + 1]; });
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.resize(cell_start_.back());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < static_cast<int>(segments_.size()); ++i)
    for_cells(segments_[i], [&](size_t c) { cell_items_[fill[c]++] = i; });
}

template <class Visit>
void Walls::for_segments_near(const Vec2& p, double limit, Visit&& visit) const {
  const auto [x0, y0] = cell_of(p - Vec2(limit, limit));
  const auto [x1, y1] = cell_of(p + Vec2(limit, limit));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const size_t c = static_cast<size_t>(y) * nx_ + x;
      for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) visit(segments_[cell_items_[k]]);
    }
}

Walls::Nearest Walls::nearest(const Vec2& p, Side side, double limit) const {
  Nearest best;
  best.distance = limit;
  const int want = side == Side::Upper ? 0 : 1;
  bool found = false;
  for_segments_near(p, limit, [&](const Segment& s) {
    if (s.side != want) return;
    const Vec2 q = closest_on_segment(p, s.a, s.b);
    const double d = (p - q).norm();
    // Ties (a vertex shared by two edges) go to the lower edge index: the same on every run.
    if (d < best.distance || (d == best.distance && found && s.edge < best.segment)) {
      best = {d, q, s.edge};
      found = true;
    }
  });
  if (!found) best.distance = INFINITY;
  return best;
}

double Walls::distance(const Vec2& p, double limit) const {
  // The least squared distance, one square root at the end: sqrt is monotone and correctly rounded, so
  // sqrt(min d^2) is min sqrt(d^2), bit for bit.
  double best2 = INFINITY;
  auto visit = [&](const Segment& s) {
    if (s.side >= 0) best2 = std::min(best2, (p - closest_on_segment(p, s.a, s.b)).squaredNorm());
  };
  if (std::isfinite(limit)) {
    // Only cells that meet the square of half-side `limit` around p can hold anything nearer.
    for_segments_near(p, limit, visit);
    return std::min(limit, std::sqrt(best2));
  }
  // Ring search: every point of a cell at Chebyshev ring r + 1 or beyond is at least r cells from q, p's
  // nearest point of the grid's box; and, that box being convex, at least sqrt(|p - q|^2 + (r cell)^2) from p
  // (the angle at q is obtuse), which is all a p outside the box can be promised.
  const auto [cx, cy] = cell_of(p);
  const double outside2 = (p - p.cwiseMax(origin_).cwiseMin(origin_ + cell_ * Vec2(nx_, ny_))).squaredNorm();
  for (int r = 0; r <= std::max(nx_, ny_); ++r) {
    for (int y = std::max(0, cy - r); y <= std::min(ny_ - 1, cy + r); ++y)
      for (int x = std::max(0, cx - r); x <= std::min(nx_ - 1, cx + r); ++x) {
        if (std::abs(x - cx) != r && std::abs(y - cy) != r) continue;  // the ring only
        const size_t c = static_cast<size_t>(y) * nx_ + x;
        for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) visit(segments_[cell_items_[k]]);
      }
    if (best2 <= outside2 + (r * cell_) * (r * cell_)) break;
  }
  return std::sqrt(best2);
}

void Walls::pieces_within(const Vec2& p, double limit, std::vector<Piece>& out) const {
  out.clear();
  // An edge whose box lies farther than limit, by more than rounding, has no point nearer: no square root.
  const double reach = limit + kSkipSlack * (1.0 + p.cwiseAbs().maxCoeff() + 2.0 * limit), reach2 = reach * reach;
  for_segments_near(p, limit, [&](const Segment& s) {
    if (s.side < 0 || box_distance2(p, s.a.cwiseMin(s.b), s.a.cwiseMax(s.b)) > reach2) return;
    const Vec2 q = closest_on_segment(p, s.a, s.b);
    const double d = (p - q).norm();
    if (d < limit) out.push_back({q, d, static_cast<int>(&s - segments_.data())});
  });
  // An edge lies in every grid cell its box meets: once each, in edge order whatever the cells' order.
  std::sort(out.begin(), out.end(), [](const Piece& a, const Piece& b) { return a.segment < b.segment; });
  out.erase(std::unique(out.begin(), out.end(), [](const Piece& a, const Piece& b) { return a.segment == b.segment; }),
            out.end());
}

bool Walls::adjacent(const Segment& s, const Segment& t) const {
  if (s.loop != t.loop) return false;
  const int n = loop_size_[s.loop], d = std::abs(s.index - t.index);
  return d <= 1 || d == n - 1;
}

std::optional<std::pair<double, double>> Walls::first_self_intersection() const {
  for (size_t c = 0; c + 1 < cell_start_.size(); ++c) {
    for (int i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
      for (int j = i + 1; j < cell_start_[c + 1]; ++j) {
        const Segment& s = segments_[cell_items_[i]];
        const Segment& t = segments_[cell_items_[j]];
        if (!adjacent(s, t) && segments_cross(s.a, s.b, t.a, t.b))
          return std::make_pair(std::min(s.l, t.l), std::max(s.l, t.l));
      }
    }
  }
  return std::nullopt;
}

}  // namespace tubeswarm

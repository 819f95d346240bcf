#include "tube/walls.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace tubeswarm {
namespace {

TEST(Walls, DistanceInAStraightTubeIsTheGapToTheNearerWall) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {20, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(3.0));
  const Walls w(t);
  EXPECT_NEAR(w.distance(Vec2(5, 0)), 2.0, 1e-12);
  EXPECT_NEAR(w.distance(Vec2(5, -2.5)), 0.5, 1e-12);
  EXPECT_NEAR(w.distance(Vec2(5, 1.9)), 0.1, 1e-12);
  EXPECT_NEAR(w.distance(Vec2(5, 1.9), 0.05), 0.05, 0.0);  // the limit caps the search
}

TEST(Walls, TerminalCrossSectionsAreNotWalls) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {20, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(2.0));
  EXPECT_NEAR(Walls(t).distance(Vec2(19.9, 0)), 2.0, 1e-12);
}

TEST(Walls, DistanceInABendIsEuclidean) {
  const Tube t(Curve({CurvePiece::arc({0, 0}, 10.0, -M_PI / 2, M_PI)}, false), WidthProfile::constant(2.0),
               WidthProfile::constant(2.0));
  const Walls w(t);
  EXPECT_NEAR(w.distance(Vec2(10.5, 0.0)), 1.5, 2e-4);  // outer wall radius 12, polyline within 1e-4
  EXPECT_NEAR(w.distance(Vec2(8.3, 0.0)), 0.3, 2e-4);   // inner wall radius 8
}

TEST(Walls, NearestFindsEachSidesClosestPointAndItsEdgeFromTheEntrance) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {20, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(3.0));
  const Walls w(t);
  const Walls::Nearest up = w.nearest(Vec2(5.3, 1.5), Walls::Side::Upper, 1.0);
  EXPECT_NEAR(up.distance, 0.5, 1e-12);
  EXPECT_NEAR((up.point - Vec2(5.3, 2.0)).norm(), 0.0, 1e-12);
  const Walls::Nearest down = w.nearest(Vec2(5.3, -2.5), Walls::Side::Lower, 1.0);
  EXPECT_NEAR(down.distance, 0.5, 1e-12);
  // Edge indices count from C(0) on both walls: the edge under x = 5.3 is the same on each.
  EXPECT_EQ(up.segment, test::edge_under(w.upper(), 5.3));
  EXPECT_EQ(down.segment, test::edge_under(w.lower(), 5.3));
  EXPECT_TRUE(std::isinf(w.nearest(Vec2(5.3, 0.0), Walls::Side::Upper, 1.0).distance));  // 2 m away: beyond the limit
}

TEST(Walls, PolylinesRunAlongIncreasingL) {
  const Tube t(Curve({CurvePiece::line({0, 0}, {20, 0})}, false), WidthProfile::constant(2.0), WidthProfile::constant(2.0));
  const Walls w(t);
  EXPECT_LT(w.upper().front().x(), w.upper().back().x());
  EXPECT_NEAR(w.upper().front().y(), 2.0, 1e-12);
  EXPECT_NEAR(w.lower().back().y(), -2.0, 1e-12);
}

// The queries look only at nearby grid cells, and pieces_within skips edges by their boxes: the same bits as
// every wall edge tried in turn, as the open tube's boundary ring orients them (p_u forward, p_d backward).
TEST(Walls, QueriesGiveTheBitsOfTryingEveryEdge) {
  std::vector<CurvePiece> pieces = spline_y_of_x({{0, 0}, {10, 1}, {20, -1}, {30, 0}}, 0.0, 0.0);
  pieces.push_back(CurvePiece::arc({30, 6}, 6.0, -M_PI / 2, M_PI / 2));
  const Tube t(Curve(std::move(pieces), false), WidthProfile::piecewise({0, 10, 20, 30}, {5, 5, 0.8, 3}),
               WidthProfile::piecewise({0, 15, 20, 40}, {4, 4, 0.8, 2}));
  const Walls w(t);
  const std::vector<Vec2>& up = w.upper();
  const std::vector<Vec2>& down = w.lower();
  struct Edge {
    Vec2 a, b;
    int segment;  // in the ring: p_u's edges, C(L), p_d's edges from the exit, C(0)
    bool upper;
    int edge;     // along its wall from C(0)
  };
  std::vector<Edge> edges;
  const int nu = static_cast<int>(up.size()), nd = static_cast<int>(down.size());
  for (int j = 0; j + 1 < nu; ++j) edges.push_back({up[j], up[j + 1], j, true, j});
  for (int j = nu; j < nu + nd - 1; ++j) edges.push_back({down[nu + nd - 1 - j], down[nu + nd - 2 - j], j, false, nu + nd - 2 - j});
  auto closest = [](const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return Vec2(a + s * ab);
  };
  // The ring search without a limit is exact anywhere, within the walls' box (the tube's robots) and far
  // outside it (a placement off the tube, beside a corner of the box); the limited searches too.
  Vec2 lo = up.front(), hi = lo;
  for (const Edge& e : edges) {
    lo = lo.cwiseMin(e.a).cwiseMin(e.b);
    hi = hi.cwiseMax(e.a).cwiseMax(e.b);
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(-3.0, 40.0), y(-7.0, 14.0);
  int near_walls = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 p(x(rng), y(rng));
    double best2 = INFINITY;
    for (const Edge& e : edges) best2 = std::min(best2, (p - closest(p, e.a, e.b)).squaredNorm());
    EXPECT_EQ(w.distance(p), std::sqrt(best2)) << p.transpose();
    for (double limit : {0.05, 0.4, 1.5, 4.0}) {
      EXPECT_EQ(w.distance(p, limit), std::min(limit, std::sqrt(best2)));
      std::vector<Walls::Piece> got;
      w.pieces_within(p, limit, got);
      std::vector<Walls::Piece> want;
      for (const Edge& e : edges) {
        const Vec2 q = closest(p, e.a, e.b);
        if ((p - q).norm() < limit) want.push_back({q, (p - q).norm(), e.segment});
      }
      near_walls += !want.empty();
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].segment, want[i].segment);
        EXPECT_EQ(got[i].distance, want[i].distance);
        EXPECT_EQ(got[i].point, want[i].point);
      }
      for (bool upper : {true, false}) {
        Walls::Nearest n;
        n.distance = limit;
        bool found = false;
        for (const Edge& e : edges) {
          if (e.upper != upper) continue;
          const Vec2 q = closest(p, e.a, e.b);
          const double d = (p - q).norm();
          if (d < n.distance || (d == n.distance && found && e.edge < n.segment)) {
            n = {d, q, e.edge};
            found = true;
          }
        }
        if (!found) n.distance = INFINITY;
        const Walls::Nearest g = w.nearest(p, upper ? Walls::Side::Upper : Walls::Side::Lower, limit);
        EXPECT_EQ(g.distance, n.distance);
        if (found) {
          EXPECT_EQ(g.segment, n.segment);
          EXPECT_EQ(g.point, n.point);
        }
      }
    }
  }
  EXPECT_GT(near_walls, 1000);  // the points met walls at every limit, not only far from them
  // Far off the box, many beside its corners, where |p - q| + r cells (q: p's nearest point of the box)
  // would promise more than the geometry does.
  std::uniform_real_distribution<double> far_x(lo.x() - 60.0, hi.x() + 60.0), far_y(lo.y() - 60.0, hi.y() + 60.0);
  int outside = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 p(far_x(rng), far_y(rng));
    double best2 = INFINITY;
    for (const Edge& e : edges) best2 = std::min(best2, (p - closest(p, e.a, e.b)).squaredNorm());
    outside += (p.array() < lo.array()).any() || (p.array() > hi.array()).any();
    EXPECT_EQ(w.distance(p), std::sqrt(best2)) << p.transpose();
  }
  EXPECT_GT(outside, 3000);
}

}  // namespace
}  // namespace tubeswarm

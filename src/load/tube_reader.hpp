// The tube's language (docs/scene-format.md, "tube"): a curve of pieces (line, arc, polyline, spline,
// parametric), each starting where the last ended, and the widths r_u(l), r_d(l) as constants, named
// pieces, knots or expressions; positions along the tube as l or as points. Checked against Assumption 1
// and the regularity of the walls (tube/regularity.hpp).
#pragma once

#include <string>
#include <vector>

#include "engine/scene.hpp"
#include "load/scene_limits.hpp"
#include "load/yaml_reader.hpp"

namespace tubeswarm::load {

// A position along the curve: l in metres, or a point [x, y] projected onto it.
double read_position(const YamlValue& v, const Curve& curve);
// A point: [x, y], or {l, offset} on the curve.
Vec2 read_point(const YamlValue& v, const Curve& curve);

// Where the curve built so far ends: the next piece starts here unless it says otherwise.
struct CurveEnd {
  bool defined = false;
  Vec2 point = Vec2::Zero();
  Vec2 tangent = Vec2(1.0, 0.0);
};

class TubeReader {
 public:
  explicit TubeReader(const SceneLimits& limits) : limits_(limits) {}
  // The tube of `v`, its walls into `walls`, checked for robots of `robots`' radii.
  Tube read_tube(const YamlValue& v, const RobotParams& robots, Walls& walls);

 private:
  Curve read_curve(const YamlValue& v, bool closed);
  std::vector<CurvePiece> read_piece(const YamlValue& v, CurveEnd& end);
  std::vector<CurvePiece> read_line(YamlMap& m, CurveEnd& end);
  std::vector<CurvePiece> read_arc(YamlMap& m, CurveEnd& end);
  std::vector<CurvePiece> read_polyline(YamlMap& m);
  std::vector<CurvePiece> read_spline(YamlMap& m);
  std::vector<CurvePiece> read_parametric(YamlMap& m);
  Vec2 start_point(YamlMap& m, const CurveEnd& end, const std::string& piece);
  WidthProfile read_width(const YamlValue& v, const Curve& curve);
  WidthProfile read_width_pieces(const YamlValue& v, const Curve& curve);

  SceneLimits limits_;
};

}  // namespace tubeswarm::load

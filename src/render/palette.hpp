// The frame renderer's palette (sRGB) and its line widths in pixels, shared by its layers (the tube, the
// robots, the HUD); and the text the HUD places.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "render/colour_map.hpp"

namespace tubeswarm::frame {

struct Colour {
  float r, g, b, a = 1.0f;
};

// The palette (sRGB): a white page, a pale tube, dark walls, green robots that stand out on both
// colour maps, red for touching, orange for inside the envelope (d_ij < 2 r_s, d_t or d_w < r_s).
inline constexpr Colour kBackground{1.0f, 1.0f, 1.0f};
inline constexpr Colour kTubeFill{0.925f, 0.94f, 0.96f};
inline constexpr Colour kWall{0.13f, 0.15f, 0.18f};
inline constexpr Colour kCurveOnPlain{0.42f, 0.45f, 0.5f, 0.9f};
inline constexpr Colour kCurveOnField{0.9f, 0.92f, 0.96f, 0.65f};
inline constexpr Colour kNarrowShade{0.55f, 0.8f, 1.0f, 0.35f};
inline constexpr Colour kNarrowEdge{0.3f, 0.6f, 0.95f, 0.9f};
inline constexpr Colour kEntrance{0.12f, 0.6f, 0.28f};
inline constexpr Colour kExit{0.8f, 0.16f, 0.26f};
inline constexpr Colour kRobot{0.21f, 0.83f, 0.56f};
inline constexpr Colour kRobotOutline{0.03f, 0.22f, 0.16f};
inline constexpr Colour kTouching{1.0f, 0.17f, 0.17f};
inline constexpr Colour kFilterRing{0.85f, 0.1f, 0.85f};  // the safety filter replaced this robot's command this step
inline constexpr int kRingSegments = 24;
inline constexpr Colour kBreaching{1.0f, 0.62f, 0.0f};  // inside the controller's envelope, not touching in Box2D
inline constexpr Colour kArrowOnField{0.97f, 0.97f, 0.97f};
inline constexpr Colour kArrowOnPlain{0.1f, 0.1f, 0.12f};
inline constexpr Colour kInk{0.1f, 0.11f, 0.13f};
inline constexpr Colour kWarningInk{0.8f, 0.1f, 0.1f};
inline constexpr Colour kSeparator{0.75f, 0.77f, 0.8f};
inline constexpr Colour kGraphOnField{1.0f, 1.0f, 1.0f, 0.55f};  // communication links (render.graph)
inline constexpr Colour kGraphOnPlain{0.2f, 0.35f, 0.75f, 0.55f};

inline constexpr double kFieldTexel = 0.25;   // [h] the density field's texel: the Gaussian is smooth at that spacing
inline constexpr int kFieldMinTexels = 16;
inline constexpr float kWallWidth = 2.0f;     // [px]
inline constexpr float kCurveWidth = 1.5f;
inline constexpr float kDash = 10.0f, kGap = 7.0f;  // [px] of the generating curve's dashes
inline constexpr float kMarkWidth = 3.0f;     // [px] entrance and exit cross-sections
inline constexpr float kArrowWidth = 1.6f;    // [px]
inline constexpr double kLabelGap = 3.0;      // [px] kept clear between a label's ink and anything drawn
inline constexpr double kLabelStep = 0.5;     // [lines] between the rings of places a label tries
inline constexpr double kLabelSearch = 1.5;   // rings reach this many times the end's half-size plus the label's

inline Rgba to_rgba8(const Colour& c) {
  auto q = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return {q(c.r), q(c.g), q(c.b), q(c.a)};
}

// A line of text in frame pixels: its baseline's start and its ink.
struct Text {
  std::string text;
  float x, y;
  Colour ink;
};

}  // namespace tubeswarm::frame

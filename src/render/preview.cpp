#include "render/preview.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "base/stopwatch.hpp"
#include "engine/simulation.hpp"
#include "load/preflight.hpp"
#include "render/frame_renderer.hpp"
#include "render/image.hpp"

namespace tubeswarm {

namespace {

constexpr double kPlotShare = 0.34;     // of the height: the width plot and the notes under the tube
constexpr double kNotesShare = 0.36;    // of the width: the notes beside the plot
constexpr int kPlotSamples = 600;       // r(l) samples across the plot
constexpr double kMarginStep = 0.01;    // [m] l spacing of the regularity margin's scan

const OverlayColour kUpperInk{0.12f, 0.36f, 0.75f, 1.0f};
const OverlayColour kLowerInk{0.85f, 0.45f, 0.1f, 1.0f};
const OverlayColour kAxisInk{0.1f, 0.11f, 0.13f, 1.0f};
const OverlayColour kGridInk{0.8f, 0.82f, 0.85f, 1.0f};
const OverlayColour kLimitInk{0.8f, 0.1f, 0.1f, 1.0f};
const OverlayColour kTwoRsInk{0.55f, 0.55f, 0.6f, 1.0f};

std::string fixed(double v, int digits) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// A round step for about `count` ticks over `span`.
double tick_step(double span, int count) {
  const double raw = span / count, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

// Whether r_u = r_d along the tube (the plot then shows one line).
bool symmetric(const Tube& tube) {
  for (int k = 0; k <= kPlotSamples; ++k) {
    const double l = tube.length() * k / kPlotSamples;
    if (tube.r_u(l).value != tube.r_d(l).value) return false;
  }
  return true;
}

}  // namespace

RegularityMargin regularity_margin(const Tube& tube) {
  RegularityMargin m;
  for (double l : tube.samples(kMarginStep)) {
    const double kappa = tube.frame(l).curvature;
    const double v = std::max(kappa * tube.r_u(l).value, -kappa * tube.r_d(l).value);
    if (v > m.worst) m = {v, l};
  }
  return m;
}

// Longer than most: one picture drawn in order (the panel, the width plot, its axes and labels, the
// findings), each part a few lines that share the layout's numbers.
PreviewReport preview(const Scene& given, const PreviewOptions& o) {
  const Clock::time_point start = Clock::now();
  Scene scene = given;
  scene.render.labels = o.labels ? RobotLabels::Ids : RobotLabels::None;
  scene.render.camera = CameraMode::Fit;
  scene.render.layer = DensityLayer::None;  // the tube as it is: at t = 0 the heat map says little
  const State state = initial_state(scene);
  FrameRenderer renderer(scene, o.width, o.height);
  PreviewReport report;

  const int plot_top = static_cast<int>(std::lround(o.height * (1.0 - kPlotShare)));
  const PixelRect tube_panel{0, 0, o.width, plot_top};
  renderer.begin_frame();
  Camera camera(CameraMode::Fit);
  renderer.draw_panel(state, "preview", camera, tube_panel);
  report.tube_view = renderer.last_view();

  // The width plot: r_u and r_d against l, r_s and 2 r_s as lines (r_c <= 2 r_s is a narrow section, r_c <= r_s
  // cannot be passed; r_c = r_u + r_d over 2).
  Overlay plot;
  const float em = static_cast<float>(renderer.font_size());
  const int notes_left = static_cast<int>(std::lround(o.width * (1.0 - kNotesShare)));
  report.plot = {static_cast<int>(4.5f * em), plot_top + static_cast<int>(1.8f * em),
                 notes_left - static_cast<int>(6.0f * em), o.height - plot_top - static_cast<int>(5.2f * em)};
  const PixelRect& a = report.plot;
  const Tube& tube = scene.tube;
  const double L = tube.length(), rs = scene.robots.safety_radius;
  double top = 2.0 * rs;
  for (int k = 0; k <= kPlotSamples; ++k) {
    const double l = L * k / kPlotSamples;
    top = std::max({top, tube.r_u(l).value, tube.r_d(l).value});
  }
  top *= 1.1;
  auto px = [&](double l, double r) {
    return Vec2(a.x + a.width * l / L, a.y + a.height * (1.0 - r / top));
  };
  const double lstep = tick_step(L, 8), rstep = tick_step(top, 4);
  for (double l = 0.0; l <= L + 1e-9; l += lstep) {
    plot.lines.push_back({{px(l, 0.0), px(l, top)}, 1.0f, kGridInk});
    plot.texts.push_back({fixed(l, lstep < 1.0 ? 1 : 0), static_cast<float>(px(l, 0).x()), static_cast<float>(a.y + a.height) + 1.3f * em, kAxisInk, true});
  }
  for (double r = 0.0; r <= top + 1e-9; r += rstep) {
    plot.lines.push_back({{px(0.0, r), px(L, r)}, 1.0f, kGridInk});
    plot.texts.push_back({fixed(r, rstep < 1.0 ? 1 : 0), static_cast<float>(a.x) - 1.6f * em, static_cast<float>(px(0, r).y()) + 0.35f * em, kAxisInk, true});
  }
  plot.lines.push_back({{px(0, top), px(0, 0), px(L, 0)}, 1.5f, kAxisInk});
  plot.lines.push_back({{px(0, rs), px(L, rs)}, 1.5f, kLimitInk});
  plot.lines.push_back({{px(0, 2 * rs), px(L, 2 * rs)}, 1.5f, kTwoRsInk});
  Overlay::Line upper{{}, 2.0f, kUpperInk}, lower{{}, 2.0f, kLowerInk};
  for (int k = 0; k <= kPlotSamples; ++k) {
    const double l = L * k / kPlotSamples;
    upper.pixels.push_back(px(l, tube.r_u(l).value));
    lower.pixels.push_back(px(l, tube.r_d(l).value));
  }
  plot.lines.push_back(lower);
  plot.lines.push_back(upper);
  // The legend, laid out by the words' own widths.
  const float label_y = static_cast<float>(a.y) - 0.5f * em;
  float legend_x = static_cast<float>(a.x) + 1.0f * em;
  for (const auto& [text, ink] : std::vector<std::pair<std::string, OverlayColour>>{
           {"r_u(l)", kUpperInk}, {"r_d(l)", kLowerInk}, {"r_s = " + fixed(rs, 3) + " m", kLimitInk},
           {"2 r_s (narrow below)", kTwoRsInk}}) {
    plot.texts.push_back({text, legend_x, label_y, ink, false});
    legend_x += renderer.text_width(text) + 1.5f * em;
  }
  plot.texts.push_back({"l [m]", static_cast<float>(a.x) + 0.5f * static_cast<float>(a.width),
                        static_cast<float>(a.y + a.height) + 2.6f * em, kAxisInk, true});
  plot.texts.push_back({"[m]", static_cast<float>(a.x) - 3.8f * em, static_cast<float>(a.y) + 0.4f * em, kAxisInk, false});

  // The notes: Assumption 1's margin, then the preflight's findings, a line each.
  std::vector<std::pair<std::string, bool>> notes;  // text, a warning
  const RegularityMargin margin = regularity_margin(tube);
  notes.push_back({scene.name + ": " + std::to_string(scene.robot_count()) + " robots, L = " + fixed(L, 2) + " m, " +
                       (tube.closed() ? "closed" : "open") + (symmetric(tube) ? ", r_d = r_u" : ""), false});
  notes.push_back({"Assumption 1: max kappa r = " + fixed(margin.worst, 3) + " < 1 (at l = " + fixed(margin.at, 2) + " m)",
                   margin.worst > 0.8});
  notes.push_back({"narrow sections (r_c <= 2 r_s): " + std::to_string(tube.narrow_sections(rs).size()), false});
  std::istringstream preflight(describe(safety_preflight(scene), scene));
  for (std::string line; std::getline(preflight, line);) {
    line.erase(0, line.find_first_not_of(' '));
    if (line.empty()) continue;
    const bool warning = line.find("warning") != std::string::npos || line.find("deadlock") != std::string::npos ||
                         line.find("touch") != std::string::npos;
    notes.push_back({line, warning});
  }
  const float notes_x = static_cast<float>(notes_left) + 0.5f * em;
  const float notes_w = static_cast<float>(o.width) - notes_x - 0.5f * em;
  float y = static_cast<float>(plot_top) + 1.6f * em;
  for (const auto& note : notes) {
    // Wrapped at words to the notes' width.
    const OverlayColour ink = note.second ? kLimitInk : kAxisInk;
    std::istringstream words(note.first);
    std::string line, word;
    auto flush = [&] {
      if (line.empty()) return;
      if (y < static_cast<float>(o.height) - 0.3f * em)
        plot.texts.push_back({line, notes_x, y, ink, false});
      y += 1.25f * em;
      line.clear();
    };
    while (words >> word) {
      const std::string longer = line.empty() ? word : line + " " + word;
      if (!line.empty() && renderer.text_width(longer) > notes_w) flush();
      line = line.empty() ? word : line + " " + word;
    }
    flush();
    y += 0.3f * em;
  }
  plot.lines.push_back({{Vec2(0, plot_top), Vec2(o.width, plot_top)}, 1.0f, kGridInk});
  renderer.draw_overlay(plot);
  write_png(o.path, renderer.end_frame());
  report.seconds = seconds_since(start);
  return report;
}

}  // namespace tubeswarm

// The frame's HUD: the top line (controller, time, counts, contacts, stalls), robot ids, the scale bar,
// the colour bar and the entrance and exit labels; and text and lines over everything (the preview's plot).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "render/frame_gpu.hpp"
#include "render/frame_renderer.hpp"

namespace tubeswarm {

using namespace frame;

namespace {

// A "nice" length for the scale bar: 1, 2 or 5 times a power of ten, at most `most`.
double nice_length(double most) {
  const double p = std::pow(10.0, std::floor(std::log10(most)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= most) return m * p;
  return p;
}

std::string format_number(double v) {
  char text[32];
  if (v == 0.0) return "0";
  const double a = std::fabs(v);
  if (a >= 1e4 || a < 1e-3) std::snprintf(text, sizeof text, "%.1e", v);
  else if (a >= 100) std::snprintf(text, sizeof text, "%.0f", v);
  else if (a >= 1) std::snprintf(text, sizeof text, "%.3g", v);
  else std::snprintf(text, sizeof text, "%.2g", v);
  return text;
}

}  // namespace

namespace {

// Text placed by the HUD: left, right-aligned, centred, or centred but kept inside the panel.
class Texts {
 public:
  Texts(const Font& font, std::vector<Text>& out) : font_(font), out_(out) {}
  void left(const std::string& s, float x, float y, const Colour& ink) { out_.push_back({s, x, y, ink}); }
  void right_aligned(const std::string& s, float right, float y, const Colour& ink) {
    out_.push_back({s, right - font_.measure(s), y, ink});
  }
  void centred(const std::string& s, float middle, float y, const Colour& ink) {
    out_.push_back({s, middle - 0.5f * font_.measure(s), y, ink});
  }
  void inside(const std::string& s, float middle, float y, const Colour& ink, const PixelRect& rect, float pad) {
    const float w = font_.measure(s);
    const float x = std::clamp(middle - 0.5f * w, static_cast<float>(rect.x) + pad, static_cast<float>(rect.x + rect.width) - pad - w);
    out_.push_back({s, x, y, ink});
  }

 private:
  const Font& font_;
  std::vector<Text>& out_;
};

bool in_area(const Vec2& p, const PixelRect& area) {
  return !(p.x() < area.x || p.x() > area.x + area.width || p.y() < area.y || p.y() > area.y + area.height);
}

}  // namespace

float FrameRenderer::hud_pad() const { return std::round(0.6f * static_cast<float>(font_.pixel_size())); }

void FrameRenderer::draw_hud(const State& state, const std::string& label, const View& view, const PixelRect& rect) {
  std::vector<Text> texts;
  hud_top_line(state, label, rect, texts);
  if (scene_.render.labels == RobotLabels::Ids) hud_robot_ids(state, view, rect, texts);
  hud_bands(view, rect, texts);
  draw_texts(texts);
}

// Top line: controller and time; counts and contacts on the right, in a short form on a narrow panel.
void FrameRenderer::hud_top_line(const State& state, const std::string& label, const PixelRect& rect,
                                 std::vector<Text>& out) const {
  Texts texts(font_, out);
  const float pad = hud_pad();
  const PixelRect top = hud_text_area(rect);
  const float baseline = static_cast<float>(top.y) + 0.5f * static_cast<float>(top.height) + 0.35f * font_.ascender();
  char text[160];
  std::snprintf(text, sizeof text, "%s    t = %.2f s", label.c_str(), state.time);
  texts.left(text, static_cast<float>(rect.x) + pad, baseline, kInk);
  const float left_end = static_cast<float>(rect.x) + pad + font_.measure(text);
  const long contacts = state.contacts_robot_robot + state.contacts_robot_wall;
  const int stalled = state.stalls.stalled_now();
  char stall_text[32] = "";
  if (stalled > 0) std::snprintf(stall_text, sizeof stall_text, "    stalled %d", stalled);
  std::snprintf(text, sizeof text, "in tube %zu    exited %d    contacts %ld%s", state.active.size(), state.exited(),
                contacts, stall_text);
  const float right = static_cast<float>(rect.x + rect.width) - pad;
  if (right - font_.measure(text) < left_end + 2.0f * pad) {  // a narrow panel: the short form
    if (stalled > 0) std::snprintf(stall_text, sizeof stall_text, ", %d stalled", stalled);
    std::snprintf(text, sizeof text, "%zu in, %d out, %ld contacts%s", state.active.size(), state.exited(), contacts,
                  stall_text);
  }
  texts.right_aligned(text, right, baseline, contacts > 0 || stalled > 0 ? kWarningInk : kInk);
}

// Robot ids at their centres (render.labels: ids), where they fall inside the view.
void FrameRenderer::hud_robot_ids(const State& state, const View& view, const PixelRect& rect, std::vector<Text>& out) const {
  Texts texts(font_, out);
  const PixelRect area = view_area(rect);
  for (int i : state.active) {
    const Vec2 p = view.to_pixel(state.pos.col(i));
    if (!in_area(p, area)) continue;
    texts.centred(std::to_string(i), static_cast<float>(p.x()), static_cast<float>(p.y()) + 0.35f * font_.ascender(), kInk);
  }
}

// The bottom band: the scale bar on the left, the colour bar (its gradient, frame and labels) on the right;
// and the entrance and exit labels above their cross-sections, when those are in view.
void FrameRenderer::hud_bands(const View& view, const PixelRect& rect, std::vector<Text>& out) {
  FrameGpu& g = *gpu_;
  const RenderParams& r = scene_.render;
  Texts texts(font_, out);
  const float line = font_.line_height();
  const float pad = hud_pad();
  Batch& hud = g.hud;
  hud.clear();
  const PixelRect area = view_area(rect);
  const float band_top = static_cast<float>(area.y + area.height);
  const float bar_y = band_top + 0.75f * line;  // [px] the bars' top
  const float bar_h = std::max(6.0f, 0.45f * line);
  const double metres = nice_length(0.2 * rect.width / view.pixels_per_metre);
  const float length = static_cast<float>(metres * view.pixels_per_metre);
  const float x0 = static_cast<float>(rect.x) + pad;
  hud.rect(x0, bar_y + 0.35f * bar_h, x0 + length, bar_y + 0.65f * bar_h, kInk);
  hud.rect(x0, bar_y, x0 + 2, bar_y + bar_h, kInk);
  hud.rect(x0 + length - 2, bar_y, x0 + length, bar_y + bar_h, kInk);
  texts.centred(format_number(metres) + " m", x0 + 0.5f * length, bar_y + bar_h + 1.05f * font_.ascender(), kInk);

  float bar_x0 = 0, bar_x1 = 0;
  if (r.layer != DensityLayer::None) {
    bar_x1 = static_cast<float>(rect.x + rect.width) - pad - 0.5f * font_.measure("0.000");
    bar_x0 = bar_x1 - std::min(0.3f * static_cast<float>(rect.width), 24.0f * static_cast<float>(font_.pixel_size()));
    const float label_y = bar_y + bar_h + 1.05f * font_.ascender();
    if (r.layer == DensityLayer::Density) {
      for (int k = 0; k <= 2; ++k)
        texts.centred(format_number(density_scale_ * k / 2), bar_x0 + (bar_x1 - bar_x0) * k / 2, label_y, kInk);
      texts.right_aligned("\u03C1 [1/m\u00B2]", bar_x0 - pad, bar_y + bar_h, kInk);
    } else {
      const std::string percent = format_number(100.0 * r.error_scale).append("%");
      texts.centred(std::string("\u2212").append(percent), bar_x0, label_y, kInk);
      texts.centred("0", 0.5f * (bar_x0 + bar_x1), label_y, kInk);
      texts.centred(std::string("+").append(percent), bar_x1, label_y, kInk);
      texts.right_aligned("(\u03C1 \u2212 \u03C1d) / \u03C1d", bar_x0 - pad, bar_y + bar_h, kInk);
    }
    hud.rect(bar_x0 - 1, bar_y - 1, bar_x1 + 1, bar_y, kInk);
    hud.rect(bar_x0 - 1, bar_y + bar_h, bar_x1 + 1, bar_y + bar_h + 1, kInk);
    hud.rect(bar_x0 - 1, bar_y, bar_x0, bar_y + bar_h, kInk);
    hud.rect(bar_x1, bar_y, bar_x1 + 1, bar_y + bar_h, kInk);
  }
  std::vector<PixelBox> bars = {{x0, bar_y, x0 + length, bar_y + bar_h}};
  if (r.layer != DensityLayer::None) bars.push_back({bar_x0 - 1, bar_y - 1, bar_x1 + 1, bar_y + bar_h + 1});
  if (!scene_.tube.closed()) hud_end_labels(view, rect, bars, out);
  if (r.layer != DensityLayer::None) draw_colour_bar_gradient(bar_x0, bar_x1, bar_y, bar_h);
  g.draw_batch(hud, pixel_to_clip(width_, height_));
}

PixelBox FrameRenderer::ink_box(const std::string& text, float x, float y) const {
  std::vector<GlyphQuad> quads;
  font_.layout(text, x, y, quads);
  PixelBox box{x, y, x, y};
  if (quads.empty()) return box;
  box = {quads[0].x0, quads[0].y0, quads[0].x1, quads[0].y1};
  for (const GlyphQuad& q : quads)
    box = {std::min<double>(box.x0, q.x0), std::min<double>(box.y0, q.y0), std::max<double>(box.x1, q.x1),
           std::max<double>(box.y1, q.y1)};
  return box;
}

// The entrance and exit labels, each where its ink box overlaps nothing drawn: not the tube (its interior,
// walls and end marks), nor the HUD's text and bars, nor the label placed before it. The first candidate is
// above the upper wall's end; then boxes round the end's cross-section, nearest first. A label with no free
// place is left out rather than drawn over the tube.
void FrameRenderer::hud_end_labels(const View& view, const PixelRect& rect, const std::vector<PixelBox>& bars,
                                   std::vector<Text>& out) {
  const Tube& tube = scene_.tube;
  const float line = font_.line_height(), pad = hud_pad();
  const double gap = kLabelGap, step = kLabelStep * line;
  std::vector<PixelBox> hud = bars;
  for (const Text& t : out) hud.push_back(ink_box(t.text, t.x, t.y));
  std::vector<Vec2> outline;
  for (const Vec2& p : scene_.walls.upper()) outline.push_back(view.to_pixel(p));
  for (auto p = scene_.walls.lower().rbegin(); p != scene_.walls.lower().rend(); ++p) outline.push_back(view.to_pixel(*p));
  placed_labels_.clear();
  auto label_end = [&](double l, const char* name, const Colour& ink, double outward) {
    const Tube::SectionEnds ends = tube.section_ends(l);
    const Vec2 upper = view.to_pixel(ends.upper), lower = view.to_pixel(ends.lower);
    const Vec2 middle = 0.5 * (upper + lower);
    if (!in_area(middle, view_area(rect))) return;
    const Vec2 along = view.to_pixel(ends.upper + outward * tube.frame(l).tangent) - upper;
    const PixelBox at_origin = ink_box(name, 0.0f, 0.0f);
    const Vec2 size(at_origin.width(), at_origin.height());
    // The place labels had before there was a choice: centred above the upper wall's end, inside the panel.
    const float advance = font_.measure(name);
    const float x = std::clamp(static_cast<float>(upper.x()) - 0.5f * advance, static_cast<float>(rect.x) + pad,
                               static_cast<float>(rect.x + rect.width) - pad - advance);
    std::vector<PixelBox> candidates = {at_origin.moved({x, upper.y() - 0.4 * line})};
    const double reach = 0.5 * std::hypot(size.x(), size.y()) + 0.5 * std::hypot(upper.x() - lower.x(), upper.y() - lower.y());
    const std::vector<PixelBox> round = label_candidates(middle, along.normalized(), size, gap, step,
                                                         static_cast<int>(std::ceil(kLabelSearch * reach / step)));
    candidates.insert(candidates.end(), round.begin(), round.end());
    // The mask covers the candidates only: a window round the end, clipped to the frame.
    PixelBox span = candidates.front();
    for (const PixelBox& c : candidates)
      span = {std::min(span.x0, c.x0), std::min(span.y0, c.y0), std::max(span.x1, c.x1), std::max(span.y1, c.y1)};
    const int wx0 = std::max(0, static_cast<int>(std::floor(span.x0)) - 1);
    const int wy0 = std::max(0, static_cast<int>(std::floor(span.y0)) - 1);
    const int wx1 = std::min(width_, static_cast<int>(std::ceil(span.x1)) + 1);
    const int wy1 = std::min(height_, static_cast<int>(std::ceil(span.y1)) + 1);
    TakenPixels taken({wx0, wy0, std::max(0, wx1 - wx0), std::max(0, wy1 - wy0)}, rect);
    taken.take_polygon(outline);
    const double wall_reach = 0.5 * kMarkWidth + gap;  // the widest line of the tube, with room to spare
    std::vector<Vec2> wall;
    for (const std::vector<Vec2>* side : {&scene_.walls.upper(), &scene_.walls.lower()}) {
      wall.clear();
      for (const Vec2& p : *side) wall.push_back(view.to_pixel(p));
      taken.take_polyline(wall, wall_reach);
    }
    for (double end : {0.0, tube.length()}) {
      const Tube::SectionEnds e = tube.section_ends(end);
      taken.take_polyline({view.to_pixel(e.lower), view.to_pixel(e.upper)}, wall_reach);
    }
    if (scene_.arena.present) {
      const Vec2 lo = scene_.arena.lo, hi = scene_.arena.hi;
      taken.take_polyline({view.to_pixel(lo), view.to_pixel({hi.x(), lo.y()}), view.to_pixel(hi),
                           view.to_pixel({lo.x(), hi.y()}), view.to_pixel(lo)}, wall_reach);
    }
    for (const PixelBox& b : hud) taken.take_box(b.grown(gap));
    for (const PlacedLabel& p : placed_labels_) taken.take_box(p.box.grown(gap));
    if (const auto box = place_label(taken, candidates, gap)) {
      const Vec2 baseline(box->x0 - at_origin.x0, box->y0 - at_origin.y0);
      out.push_back({name, static_cast<float>(baseline.x()), static_cast<float>(baseline.y()), ink});
      placed_labels_.push_back({name, *box});
    }
  };
  label_end(0.0, "entrance", kEntrance, -1.0);
  label_end(tube.length(), "exit", kExit, 1.0);
}

// The colour bar's gradient: a quad in pixels through the field shader's layer 2.
void FrameRenderer::draw_colour_bar_gradient(float x0, float x1, float y, float height) {
  FrameGpu& g = *gpu_;
  const float quad[] = {x0, y, x1, y, x1, y + height, x0, y, x1, y + height, x0, y + height};
  const Mat3 to_bar = {1.0f / (x1 - x0), 0, 0, 0, 0, 0, -x0 / (x1 - x0), 0, 1};
  const Mat3 pixels = pixel_to_clip(width_, height_);
  g.field.use();
  g.field.set("layer", 2);
  g.field.set_mat3("to_clip", pixels.data());
  g.field.set_mat3("to_field", to_bar.data());
  g.field.set("colour_map", 1);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_1D, g.maps[scene_.render.layer == DensityLayer::Error ? 1 : 0]);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(g.bar_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.bar_vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, 6);
}

void FrameRenderer::draw_texts(const std::vector<frame::Text>& texts) {
  FrameGpu& g = *gpu_;
  const Mat3 pixels = pixel_to_clip(width_, height_);
  // Text, one draw per ink.
  g.text.use();
  g.text.set_mat3("to_clip", pixels.data());
  g.text.set("glyphs", 0);
  glBindTexture(GL_TEXTURE_2D, g.glyph_texture);
  glBindVertexArray(g.text_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.text_vbo);
  for (const Text& t : texts) {
    g.quads.clear();
    font_.layout(t.text, t.x, t.y, g.quads);
    g.text_vertices.clear();
    for (const GlyphQuad& q : g.quads)
      g.text_vertices.insert(g.text_vertices.end(), {q.x0, q.y0, q.u0, q.v0, q.x1, q.y0, q.u1, q.v0, q.x1, q.y1, q.u1, q.v1,
                                                     q.x0, q.y0, q.u0, q.v0, q.x1, q.y1, q.u1, q.v1, q.x0, q.y1, q.u0, q.v1});
    if (g.text_vertices.empty()) continue;
    g.text.set("ink", t.ink.r, t.ink.g, t.ink.b, t.ink.a);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.text_vertices.size() * sizeof(float)),
                 g.text_vertices.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(g.text_vertices.size() / 4));
  }
}

void FrameRenderer::draw_overlay(const Overlay& overlay) {
  FrameGpu& g = *gpu_;
  glDisable(GL_SCISSOR_TEST);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  Batch& b = g.hud;
  b.clear();
  for (const Overlay::Line& line : overlay.lines)
    b.polyline(line.pixels, line.width, {line.colour.r, line.colour.g, line.colour.b, line.colour.a});
  g.draw_batch(b, pixel_to_clip(width_, height_));
  std::vector<Text> texts;
  for (const Overlay::Text& t : overlay.texts)
    texts.push_back({t.text, t.centred ? t.x - 0.5f * font_.measure(t.text) : t.x, t.y,
                     {t.colour.r, t.colour.g, t.colour.b, t.colour.a}});
  draw_texts(texts);
}

}  // namespace tubeswarm

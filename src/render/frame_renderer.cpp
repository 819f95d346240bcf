#include "render/frame_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "density.hpp"
#include "render/colour_map.hpp"
#include "render/gl.hpp"

namespace tubeswarm {

namespace {

struct Colour {
  float r, g, b, a = 1.0f;
};

// The palette (sRGB): a white page, a pale tube, dark walls, green robots that stand out on both
// colour maps, red for touching, orange for inside the envelope (d_ij < 2 r_s, d_t or d_w < r_s).
constexpr Colour kBackground{1.0f, 1.0f, 1.0f};
constexpr Colour kTubeFill{0.925f, 0.94f, 0.96f};
constexpr Colour kWall{0.13f, 0.15f, 0.18f};
constexpr Colour kCurveOnPlain{0.42f, 0.45f, 0.5f, 0.9f};
constexpr Colour kCurveOnField{0.9f, 0.92f, 0.96f, 0.65f};
constexpr Colour kNarrowShade{0.55f, 0.8f, 1.0f, 0.35f};
constexpr Colour kNarrowEdge{0.3f, 0.6f, 0.95f, 0.9f};
constexpr Colour kEntrance{0.12f, 0.6f, 0.28f};
constexpr Colour kExit{0.8f, 0.16f, 0.26f};
constexpr Colour kRobot{0.21f, 0.83f, 0.56f};
constexpr Colour kRobotOutline{0.03f, 0.22f, 0.16f};
constexpr Colour kTouching{1.0f, 0.17f, 0.17f};
constexpr Colour kFilterRing{0.85f, 0.1f, 0.85f};  // the safety filter replaced this robot's command this step
constexpr int kRingSegments = 24;
constexpr Colour kBreaching{1.0f, 0.62f, 0.0f};  // inside the controller's envelope, not touching in Box2D
constexpr Colour kArrowOnField{0.97f, 0.97f, 0.97f};
constexpr Colour kArrowOnPlain{0.1f, 0.1f, 0.12f};
constexpr Colour kInk{0.1f, 0.11f, 0.13f};
constexpr Colour kWarningInk{0.8f, 0.1f, 0.1f};
constexpr Colour kSeparator{0.75f, 0.77f, 0.8f};
constexpr Colour kGraphOnField{1.0f, 1.0f, 1.0f, 0.55f};  // communication links (render.graph)
constexpr Colour kGraphOnPlain{0.2f, 0.35f, 0.75f, 0.55f};

constexpr double kFieldTexel = 0.25;   // [h] the density field's texel: the Gaussian is smooth at that spacing
constexpr int kFieldMinTexels = 16;
constexpr float kWallWidth = 2.0f;     // [px]
constexpr float kCurveWidth = 1.5f;
constexpr float kDash = 10.0f, kGap = 7.0f;  // [px] of the generating curve's dashes
constexpr float kMarkWidth = 3.0f;     // [px] entrance and exit cross-sections
constexpr float kArrowWidth = 1.6f;    // [px]

Rgba to_rgba8(const Colour& c) {
  auto q = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return {q(c.r), q(c.g), q(c.b), q(c.a)};
}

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

// Triangles with one colour per vertex, collected on the CPU and drawn in one call.
struct FrameRenderer::Batch {
  std::vector<float> v;  // x, y, r, g, b, a per vertex

  void clear() { v.clear(); }
  void vertex(const Vec2& p, const Colour& c) {
    v.insert(v.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), c.r, c.g, c.b, c.a});
  }
  void triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Colour& k) {
    vertex(a, k);
    vertex(b, k);
    vertex(c, k);
  }
  void quad(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, const Colour& k) {
    triangle(a, b, c, k);
    triangle(a, c, d, k);
  }
  void segment(const Vec2& a, const Vec2& b, double width, const Colour& k) {
    const Vec2 d = b - a;
    const double n = d.norm();
    if (n <= 0.0) return;
    const Vec2 side = Vec2(-d.y(), d.x()) * (0.5 * width / n);
    quad(a + side, a - side, b - side, b + side, k);
  }
  void polyline(const std::vector<Vec2>& p, double width, const Colour& k) {
    for (size_t i = 1; i < p.size(); ++i) segment(p[i - 1], p[i], width, k);
  }
  void rect(double x0, double y0, double x1, double y1, const Colour& k) {
    quad({x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, k);
  }
  // A ring of `segments` quads between radius - width / 2 and radius + width / 2 around c.
  void ring(const Vec2& c, double radius, double width, const Colour& k, int segments) {
    const double inner = radius - 0.5 * width, outer = radius + 0.5 * width, step = 2.0 * std::numbers::pi / segments;
    for (int s = 0; s < segments; ++s) {
      const Vec2 a(std::cos(s * step), std::sin(s * step)), b(std::cos((s + 1) * step), std::sin((s + 1) * step));
      quad(c + inner * a, c + outer * a, c + outer * b, c + inner * b, k);
    }
  }
};

struct FrameRenderer::Gpu {
  ShaderProgram shape, disc, kernel, field, text;
  GLuint msaa_fbo = 0, msaa_colour = 0, resolve_fbo = 0, resolve_colour = 0;
  GLuint field_fbo = 0, field_texture = 0;
  int field_width = 0, field_height = 0;
  int field_nx = 0, field_ny = 0;  // the corner of the field the last splat filled, over field_seen
  Bounds field_seen{};
  GLuint maps[2] = {0, 0};  // 1D textures of ColourMap::Density and ColourMap::Error
  GLuint glyph_texture = 0;
  GLuint shape_vao = 0, shape_vbo = 0;
  GLuint disc_vao = 0, kernel_vao = 0, corner_vbo = 0, instance_vbo = 0;
  GLuint interior_vao = 0, interior_vbo = 0;
  GLsizei interior_vertices = 0;
  GLuint bar_vao = 0, bar_vbo = 0;
  GLuint text_vao = 0, text_vbo = 0;
  int samples = 1;

  Batch under, over, hud;           // world geometry under and over the robots; HUD pixels
  std::vector<unsigned char> instances;  // per robot: centre (2 floats) + fill (4 bytes)
  std::vector<GlyphQuad> quads;
  std::vector<float> text_vertices;

  ~Gpu() {
    const GLuint framebuffers[] = {msaa_fbo, resolve_fbo, field_fbo};
    glDeleteFramebuffers(3, framebuffers);
    glDeleteRenderbuffers(1, &msaa_colour);
    const GLuint textures[] = {resolve_colour, field_texture, maps[0], maps[1], glyph_texture};
    glDeleteTextures(5, textures);
    const GLuint arrays[] = {shape_vao, disc_vao, kernel_vao, interior_vao, bar_vao, text_vao};
    glDeleteVertexArrays(6, arrays);
    const GLuint buffers[] = {shape_vbo, corner_vbo, instance_vbo, interior_vbo, bar_vbo, text_vbo};
    glDeleteBuffers(6, buffers);
  }

  void draw_batch(const Batch& b, const Mat3& to_clip) {
    if (b.v.empty()) return;
    shape.use();
    shape.set_mat3("to_clip", to_clip.data());
    glBindVertexArray(shape_vao);
    glBindBuffer(GL_ARRAY_BUFFER, shape_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(b.v.size() * sizeof(float)), b.v.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(b.v.size() / 6));
  }
};

namespace {

constexpr GLsizei kInstanceStride = 2 * sizeof(float) + 4;

GLuint colour_map_texture(ColourMap map) {
  const std::vector<Rgba> table = colour_table(map);
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_1D, t);
  glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA8, static_cast<GLsizei>(table.size()), 0, GL_RGBA, GL_UNSIGNED_BYTE,
               table.data());
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  return t;
}

// A new vertex array with a new buffer, both bound, for the attributes that follow.
void vertex_array(GLuint& vao, GLuint& vbo) {
  glGenVertexArrays(1, &vao);
  glGenBuffers(1, &vbo);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
}

void float_attribute(GLuint index, int size, GLsizei stride, size_t offset) {
  glEnableVertexAttribArray(index);
  glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offset));
}

}  // namespace

FrameRenderer::FrameRenderer(const Scene& scene, int width, int height, const std::string& font_file)
    : scene_(scene),
      width_(width),
      height_(height),
      font_(font_file, std::clamp(static_cast<int>(std::lround(height / 34.0)), 10, 64)),
      gpu_(std::make_unique<Gpu>()),
      image_(width, height),
      narrow_(scene.tube.narrow_sections(scene.robots.safety_radius)) {
  if (scene.render.estimates) estimate_fill_ = colour_table(ColourMap::Density);
  Gpu& g = *gpu_;
  g.shape = ShaderProgram("shape.vert", "shape.frag");
  g.disc = ShaderProgram("disc.vert", "disc.frag");
  g.kernel = ShaderProgram("kernel.vert", "kernel.frag");
  g.field = ShaderProgram("field.vert", "field.frag");
  g.text = ShaderProgram("text.vert", "text.frag");

  // The frame: a multisampled colour buffer, resolved into a single-sampled one that is read back.
  g.samples = std::min(scene.render.samples, context_.max_samples());
  glGenFramebuffers(1, &g.msaa_fbo);
  glGenRenderbuffers(1, &g.msaa_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, g.msaa_colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, g.samples > 1 ? g.samples : 0, GL_RGBA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.msaa_colour);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL cannot render " + std::to_string(width) + "x" + std::to_string(height) +
                             " frames with " + std::to_string(g.samples) + " samples");
  glGenFramebuffers(1, &g.resolve_fbo);
  glGenTextures(1, &g.resolve_colour);
  glBindTexture(GL_TEXTURE_2D, g.resolve_colour);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindFramebuffer(GL_FRAMEBUFFER, g.resolve_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.resolve_colour, 0);

  // The density field: one float per texel, the kernels added by the blend stage.
  g.field_width = width;
  g.field_height = height;
  glGenFramebuffers(1, &g.field_fbo);
  glGenTextures(1, &g.field_texture);
  glBindTexture(GL_TEXTURE_2D, g.field_texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, width, height, 0, GL_RED, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindFramebuffer(GL_FRAMEBUFFER, g.field_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.field_texture, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL cannot render into a float texture");

  g.maps[0] = colour_map_texture(ColourMap::Density);
  g.maps[1] = colour_map_texture(ColourMap::Error);

  glGenTextures(1, &g.glyph_texture);
  glBindTexture(GL_TEXTURE_2D, g.glyph_texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, font_.atlas_width(), font_.atlas_height(), 0, GL_RED, GL_UNSIGNED_BYTE,
               font_.atlas().data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

  // Shapes: x, y, r, g, b, a.
  vertex_array(g.shape_vao, g.shape_vbo);
  float_attribute(0, 2, 6 * sizeof(float), 0);
  float_attribute(1, 4, 6 * sizeof(float), 2 * sizeof(float));

  // Robots: a unit quad's corners, and per instance a centre and a fill colour.
  const float corners[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
  glGenBuffers(1, &g.corner_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.corner_vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glGenBuffers(1, &g.instance_vbo);
  for (GLuint* vao : {&g.disc_vao, &g.kernel_vao}) {
    glGenVertexArrays(1, vao);
    glBindVertexArray(*vao);
    glBindBuffer(GL_ARRAY_BUFFER, g.corner_vbo);
    float_attribute(0, 2, 2 * sizeof(float), 0);
    glBindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
    float_attribute(1, 2, kInstanceStride, 0);
    glVertexAttribDivisor(1, 1);
    if (vao == &g.disc_vao) {
      glEnableVertexAttribArray(2);
      glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, kInstanceStride,
                            reinterpret_cast<const void*>(2 * sizeof(float)));
      glVertexAttribDivisor(2, 1);
    }
  }

  // The tube's interior: a strip of cross-sections, each vertex with its l and r_c(l), at the l of every
  // vertex of either wall polyline (which follow the walls to 1e-4 m): quads as wide as the walls allow,
  // since sliver triangles make every pixel an edge pixel, the slow path of multisampling.
  const Tube& tube = scene.tube;
  std::vector<double> ls(scene.walls.upper_l());
  ls.insert(ls.end(), scene.walls.lower_l().begin(), scene.walls.lower_l().end());
  if (tube.closed()) ls.push_back(tube.length());
  std::sort(ls.begin(), ls.end());
  ls.erase(std::unique(ls.begin(), ls.end(), [](double a, double b) { return b - a < 1e-9; }), ls.end());
  std::vector<float> strip;
  for (double l : ls) {
    const float rc = static_cast<float>(tube.r_c(l).value);
    const Tube::SectionEnds ends = tube.section_ends(l);
    for (const Vec2& p : {ends.lower, ends.upper})
      strip.insert(strip.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(l), rc});
  }
  g.interior_vertices = static_cast<GLsizei>(strip.size() / 4);
  vertex_array(g.interior_vao, g.interior_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(strip.size() * sizeof(float)), strip.data(), GL_STATIC_DRAW);
  float_attribute(0, 2, 4 * sizeof(float), 0);
  float_attribute(1, 1, 4 * sizeof(float), 2 * sizeof(float));
  float_attribute(2, 1, 4 * sizeof(float), 3 * sizeof(float));

  // The colour bar: a quad in pixels through the field shader's layer 2 (attributes 1 and 2 unused).
  vertex_array(g.bar_vao, g.bar_vbo);
  float_attribute(0, 2, 2 * sizeof(float), 0);

  // Text: x, y, u, v.
  vertex_array(g.text_vao, g.text_vbo);
  float_attribute(0, 2, 4 * sizeof(float), 0);
  float_attribute(1, 2, 4 * sizeof(float), 2 * sizeof(float));
  glBindVertexArray(0);
  check_gl("setting up the renderer");
}

FrameRenderer::~FrameRenderer() = default;

int FrameRenderer::samples() const { return gpu_->samples; }

int FrameRenderer::view_margin(const PixelRect& panel) const {
  return std::max(6, static_cast<int>(std::lround(0.025 * std::min(panel.width, panel.height))));
}

PixelRect FrameRenderer::hud_text_area(const PixelRect& panel) const {
  const int top = scene_.render.hud ? static_cast<int>(std::lround(1.7 * font_.line_height())) : 0;
  return {panel.x, panel.y, panel.width, top};
}

PixelRect FrameRenderer::view_area(const PixelRect& panel) const {
  if (!scene_.render.hud) return panel;
  const int top = hud_text_area(panel).height;
  const int bottom = static_cast<int>(std::lround(2.8 * font_.line_height()));
  return {panel.x, panel.y + top, panel.width, std::max(1, panel.height - top - bottom)};
}

void FrameRenderer::begin_frame() {
  frame_start_ = std::chrono::steady_clock::now();
  glBindFramebuffer(GL_FRAMEBUFFER, gpu_->msaa_fbo);
  glViewport(0, 0, width_, height_);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(kBackground.r, kBackground.g, kBackground.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

void FrameRenderer::splat_density(const State& state, const View& view, const PixelRect& rect) {
  Gpu& g = *gpu_;
  const double h = scene_.controller.h;
  const Bounds seen = view.visible();
  const double texel = std::max(kFieldTexel * h, 1.0 / view.pixels_per_metre);
  const int nx = std::clamp(static_cast<int>(std::ceil((seen.hi.x() - seen.lo.x()) / texel)), kFieldMinTexels,
                            std::min(rect.width, g.field_width));
  const int ny = std::clamp(static_cast<int>(std::ceil((seen.hi.y() - seen.lo.y()) / texel)), kFieldMinTexels,
                            std::min(rect.height, g.field_height));
  // World -> the field's clip space over its nx x ny corner, and world -> its texture coordinates.
  const double sx = 1.0 / (seen.hi.x() - seen.lo.x()), sy = 1.0 / (seen.hi.y() - seen.lo.y());
  const Mat3 to_field_clip = {static_cast<float>(2 * sx), 0, 0, 0, static_cast<float>(2 * sy), 0,
                              static_cast<float>(-1 - 2 * sx * seen.lo.x()), static_cast<float>(-1 - 2 * sy * seen.lo.y()), 1};
  const double fx = static_cast<double>(nx) / g.field_width, fy = static_cast<double>(ny) / g.field_height;
  const Mat3 to_field = {static_cast<float>(sx * fx), 0, 0, 0, static_cast<float>(sy * fy), 0,
                         static_cast<float>(-sx * seen.lo.x() * fx), static_cast<float>(-sy * seen.lo.y() * fy), 1};
  g.field.use();
  g.field.set_mat3("to_field", to_field.data());

  g.field_nx = nx;
  g.field_ny = ny;
  g.field_seen = seen;
  glBindFramebuffer(GL_FRAMEBUFFER, g.field_fbo);
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, nx, ny);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  const auto n = static_cast<GLsizei>(state.active.size());
  if (n > 0) {
    glEnable(GL_BLEND);
    glBlendEquation(GL_FUNC_ADD);
    glBlendFunc(GL_ONE, GL_ONE);  // the KDE's sum over j
    g.kernel.use();
    g.kernel.set_mat3("to_clip", to_field_clip.data());
    g.kernel.set("reach", static_cast<float>(kKernelReach * h));
    g.kernel.set("bandwidth", static_cast<float>(h));
    g.kernel.set("weight", static_cast<float>(1.0 / (2.0 * M_PI * n * h * h)));  // 1 / (2 pi N h^2)
    glBindVertexArray(g.kernel_vao);
    glDrawArraysInstanced(GL_TRIANGLES, 0, 6, n);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  glViewport(0, 0, width_, height_);
}

std::vector<FrameRenderer::FieldSample> FrameRenderer::density_field() const {
  const Gpu& g = *gpu_;
  std::vector<float> texels(static_cast<size_t>(g.field_nx) * g.field_ny);
  if (texels.empty()) return {};
  glBindFramebuffer(GL_FRAMEBUFFER, g.field_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, g.field_nx, g.field_ny, GL_RED, GL_FLOAT, texels.data());
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  check_gl("reading the density field back");
  const Vec2 size = g.field_seen.hi - g.field_seen.lo;
  std::vector<FieldSample> out;
  out.reserve(texels.size());
  for (int y = 0; y < g.field_ny; ++y)
    for (int x = 0; x < g.field_nx; ++x)
      out.push_back({g.field_seen.lo + Vec2((x + 0.5) / g.field_nx * size.x(), (y + 0.5) / g.field_ny * size.y()),
                     texels[static_cast<size_t>(y) * g.field_nx + x]});
  return out;
}

void FrameRenderer::draw_interior(const OccupiedRegion& region, bool empty, const View& view) {
  Gpu& g = *gpu_;
  const RenderParams& r = scene_.render;
  g.field.use();
  g.field.set_mat3("to_clip", view.world_to_clip(width_, height_).data());
  const int layer = r.layer == DensityLayer::Density ? 0 : r.layer == DensityLayer::Error ? 1 : 3;
  g.field.set("layer", layer);
  g.field.set("plain", kTubeFill.r, kTubeFill.g, kTubeFill.b, 1.0f);
  g.field.set("scale", static_cast<float>(r.layer == DensityLayer::Error ? r.error_scale : density_scale_));
  g.field.set("region_start", static_cast<float>(region.l_b));
  g.field.set("region_length", empty ? -1.0f : static_cast<float>(region.l_f - region.l_b));
  g.field.set("tube_length", static_cast<float>(scene_.tube.length()));
  g.field.set("closed", scene_.tube.closed() ? 1 : 0);
  g.field.set("A", static_cast<float>(region.A));
  g.field.set("field", 0);
  g.field.set("colour_map", 1);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.field_texture);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_1D, g.maps[r.layer == DensityLayer::Error ? 1 : 0]);
  glActiveTexture(GL_TEXTURE0);
  glDisable(GL_BLEND);
  glBindVertexArray(g.interior_vao);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, g.interior_vertices);
}

void FrameRenderer::draw_panel(const State& state, const std::string& label, Camera& camera, const PixelRect& rect) {
  Gpu& g = *gpu_;
  const RenderParams& r = scene_.render;
  const Tube& tube = scene_.tube;
  // R_O of the positions drawn (state.occupied describes those at the start of the last step).
  robot_l_.clear();
  for (int i : state.active) robot_l_.push_back(tube.project(state.pos.col(i), state.coord[i].l).l);
  const OccupiedRegion region = occupied_region(tube, robot_l_);
  const View view = camera.view(scene_, state, region, view_area(rect), view_margin(rect), 1.0 / r.fps);
  last_view_ = view;
  const double px = 1.0 / view.pixels_per_metre;  // [m] one pixel
  const Mat3 world = view.world_to_clip(width_, height_);

  if (r.layer != DensityLayer::None) {
    // The instances first: the kernels and the discs read the same buffer.
    g.instances.resize(state.active.size() * kInstanceStride);
    for (size_t k = 0; k < state.active.size(); ++k) {
      const int i = state.active[k];
      const float xy[2] = {static_cast<float>(state.pos(0, i)), static_cast<float>(state.pos(1, i))};
      std::memcpy(&g.instances[k * kInstanceStride], xy, sizeof xy);
    }
    glBindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.instances.size()), g.instances.data(), GL_STREAM_DRAW);
    splat_density(state, view, rect);
  }
  glEnable(GL_SCISSOR_TEST);
  glScissor(rect.x, rect.y, rect.width, rect.height);  // frame rows run top first in GL's buffer too
  draw_interior(region, state.active.empty(), view);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  // Under the robots: narrow sections, the generating curve, the walls, entrance and exit.
  Batch& under = g.under;
  under.clear();
  for (const NarrowSection& n : narrow_) {
    const int steps = std::max(2, static_cast<int>(std::ceil((n.to - n.from) / (4 * px))));
    for (int k = 0; k < steps; ++k) {
      const double a = n.from + (n.to - n.from) * k / steps, b = n.from + (n.to - n.from) * (k + 1) / steps;
      const Tube::SectionEnds at_a = tube.section_ends(a), at_b = tube.section_ends(b);
      under.quad(at_a.lower, at_b.lower, at_b.upper, at_a.upper, kNarrowShade);
    }
    for (double l : {n.from, n.to}) {
      const Tube::SectionEnds ends = tube.section_ends(l);
      under.segment(ends.lower, ends.upper, kCurveWidth * px, kNarrowEdge);
    }
  }
  const Colour curve = r.layer == DensityLayer::Density ? kCurveOnField : kCurveOnPlain;
  const double dash = kDash * px, gap = kGap * px;
  std::vector<Vec2> points;
  for (double l = 0.0; l < tube.length(); l += dash + gap) {
    points.clear();
    const double end = std::min(l + dash, tube.length());
    for (int k = 0; k <= 4; ++k) points.push_back(tube.frame(l + (end - l) * k / 4).point);
    under.polyline(points, kCurveWidth * px, curve);
  }
  if (scene_.arena.present) {  // the testbed's floor, whose edges are Box2D walls too
    const Vec2 lo = scene_.arena.lo, hi = scene_.arena.hi;
    under.polyline({lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}, lo}, kWallWidth * px, kWall);
  }
  under.polyline(scene_.walls.upper(), kWallWidth * px, kWall);
  under.polyline(scene_.walls.lower(), kWallWidth * px, kWall);
  if (r.graph) {  // the links the controller used in its last step, between the controlled points
    const Colour link = r.layer == DensityLayer::Density ? kGraphOnField : kGraphOnPlain;
    for (auto [a, b] : state.links) under.segment(state.pos.col(a), state.pos.col(b), kArrowWidth * px, link);
  }
  if (scene_.walls.closed()) {
    under.segment(scene_.walls.upper().back(), scene_.walls.upper().front(), kWallWidth * px, kWall);
    under.segment(scene_.walls.lower().back(), scene_.walls.lower().front(), kWallWidth * px, kWall);
  } else {
    const Tube::SectionEnds entrance = tube.section_ends(0.0), way_out = tube.section_ends(tube.length());
    under.segment(entrance.lower, entrance.upper, kMarkWidth * px, kEntrance);
    under.segment(way_out.lower, way_out.upper, kMarkWidth * px, kExit);
  }
  g.draw_batch(under, world);

  // The robots: their bodies, discs of body_radius (r_s by default) at their centres, red while touching,
  // orange in breach of the envelope; a unicycle's heading as a tick from its centre to its rim; arrows
  // from the rim along v_i, from the controlled point (the centre but for unicycles).
  const double rs = scene_.robots.safety_radius, body = scene_.robots.body_radius;
  const double rs_px = body * view.pixels_per_metre;
  const bool headings = scene_.robots.model == RobotModel::Unicycle;
  g.instances.resize(state.active.size() * kInstanceStride);
  Batch& over = g.over;
  over.clear();
  const Colour arrow = r.layer == DensityLayer::Density ? kArrowOnField : kArrowOnPlain;
  for (size_t k = 0; k < state.active.size(); ++k) {
    const int i = state.active[k];
    const Vec2 p = state.pos.col(i), c = state.centre.col(i);
    const float xy[2] = {static_cast<float>(c.x()), static_cast<float>(c.y())};
    std::memcpy(&g.instances[k * kInstanceStride], xy, sizeof xy);
    if (headings) {
      const Vec2 ahead(std::cos(state.heading[i]), std::sin(state.heading[i]));
      over.segment(c, c + ahead * body, kArrowWidth * px, kRobotOutline);
    }
    const bool touching = state.physics && state.physics->touching(i);
    const bool breaching = static_cast<size_t>(i) < state.breaching.size() && state.breaching[i];
    Rgba fill = to_rgba8(touching ? kTouching : breaching ? kBreaching : kRobot);
    if (!touching && !breaching && !estimate_fill_.empty() && static_cast<size_t>(i) < state.estimate.size() &&
        std::isfinite(state.estimate[i].rho_hat)) {  // its own rho_hat_i on the density bar's scale
      const double at = std::clamp(state.estimate[i].rho_hat / density_scale_, 0.0, 1.0);
      fill = estimate_fill_[static_cast<size_t>(std::lround(at * (estimate_fill_.size() - 1)))];
    }
    std::memcpy(&g.instances[k * kInstanceStride + 2 * sizeof(float)], fill.data(), 4);
    if (static_cast<size_t>(i) < state.filtered.size() && state.filtered[i])  // a ring just outside the body
      over.ring(c, body + 2.0 * kArrowWidth * px, kArrowWidth * px, kFilterRing, kRingSegments);
    if (!r.velocity_arrows) continue;
    // Length proportional to speed: 2 r_s at v_max.
    const Vec2 v = state.vel.col(i);
    const double speed = v.norm();
    const double length = 2.0 * rs * speed / scene_.controller.v_max;
    if (length * view.pixels_per_metre < 3.0) continue;
    const Vec2 u = v / speed, side(-u.y(), u.x());
    const Vec2 start = p + u * rs, tip = start + u * length;
    const double head = std::min(0.45 * length, std::max(4.0 * px, 0.35 * rs));
    over.segment(start, tip - u * head, kArrowWidth * px, arrow);
    over.triangle(tip, tip - u * head + side * (0.5 * head), tip - u * head - side * (0.5 * head), arrow);
  }
  glBindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.instances.size()), g.instances.data(), GL_STREAM_DRAW);
  if (!state.active.empty()) {
    g.disc.use();
    g.disc.set_mat3("to_clip", world.data());
    g.disc.set("radius", static_cast<float>(body));
    g.disc.set("pixels_per_metre", static_cast<float>(view.pixels_per_metre));
    g.disc.set("outline_width", rs_px < 2.0 ? 0.0f : static_cast<float>(std::clamp(0.15 * rs_px, 0.75, 2.0)));
    g.disc.set("outline", kRobotOutline.r, kRobotOutline.g, kRobotOutline.b, 1.0f);
    glBindVertexArray(g.disc_vao);
    glDrawArraysInstanced(GL_TRIANGLES, 0, 6, static_cast<GLsizei>(state.active.size()));
  }
  g.draw_batch(over, world);
  if (r.hud) draw_hud(state, label, view, rect);
  if (rect.x > 0 || rect.y > 0) {  // a hairline between the panels of one frame
    Batch& line = g.hud;
    line.clear();
    if (rect.y > 0) line.rect(rect.x, rect.y, rect.x + rect.width, rect.y + 1, kSeparator);
    if (rect.x > 0) line.rect(rect.x, rect.y, rect.x + 1, rect.y + rect.height, kSeparator);
    g.draw_batch(line, pixel_to_clip(width_, height_));
  }
  glDisable(GL_SCISSOR_TEST);
  check_gl("drawing a panel");
}

struct FrameRenderer::Text {
  std::string text;
  float x, y;  // baseline start [px]
  Colour ink;
};

void FrameRenderer::draw_hud(const State& state, const std::string& label, const View& view, const PixelRect& rect) {
  Gpu& g = *gpu_;
  const RenderParams& r = scene_.render;
  const Mat3 pixels = pixel_to_clip(width_, height_);
  const float line = font_.line_height();
  const float pad = std::round(0.6f * static_cast<float>(font_.pixel_size()));
  std::vector<Text> texts;
  auto right_aligned = [&](const std::string& s, float right, float y, const Colour& ink) {
    texts.push_back({s, right - font_.measure(s), y, ink});
  };
  auto centred = [&](const std::string& s, float middle, float y, const Colour& ink) {
    texts.push_back({s, middle - 0.5f * font_.measure(s), y, ink});
  };
  // Kept inside the panel, however near its edge the point is.
  auto inside = [&](const std::string& s, float middle, float y, const Colour& ink) {
    const float w = font_.measure(s);
    const float x = std::clamp(middle - 0.5f * w, static_cast<float>(rect.x) + pad, static_cast<float>(rect.x + rect.width) - pad - w);
    texts.push_back({s, x, y, ink});
  };

  // Top line: controller and time; counts and contacts on the right.
  const PixelRect top = hud_text_area(rect);
  const float baseline = static_cast<float>(top.y) + 0.5f * static_cast<float>(top.height) + 0.35f * font_.ascender();
  char text[160];
  std::snprintf(text, sizeof text, "%s    t = %.2f s", label.c_str(), state.time);
  texts.push_back({text, static_cast<float>(rect.x) + pad, baseline, kInk});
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
  right_aligned(text, right, baseline, contacts > 0 || stalled > 0 ? kWarningInk : kInk);

  // Robot ids at their centres (render.labels: ids), where they fall inside the view.
  if (r.labels == RobotLabels::Ids) {
    const PixelRect area = view_area(rect);
    for (int i : state.active) {
      const Vec2 p = view.to_pixel(state.pos.col(i));
      if (p.x() < area.x || p.x() > area.x + area.width || p.y() < area.y || p.y() > area.y + area.height) continue;
      centred(std::to_string(i), static_cast<float>(p.x()), static_cast<float>(p.y()) + 0.35f * font_.ascender(), kInk);
    }
  }

  // Bottom band: scale bar on the left, colour bar on the right.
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
  centred(format_number(metres) + " m", x0 + 0.5f * length, bar_y + bar_h + 1.05f * font_.ascender(), kInk);

  float bar_x0 = 0, bar_x1 = 0;
  if (r.layer != DensityLayer::None) {
    bar_x1 = static_cast<float>(rect.x + rect.width) - pad - 0.5f * font_.measure("0.000");
    bar_x0 = bar_x1 - std::min(0.3f * static_cast<float>(rect.width), 24.0f * static_cast<float>(font_.pixel_size()));
    const float label_y = bar_y + bar_h + 1.05f * font_.ascender();
    if (r.layer == DensityLayer::Density) {
      for (int k = 0; k <= 2; ++k)
        centred(format_number(density_scale_ * k / 2), bar_x0 + (bar_x1 - bar_x0) * k / 2, label_y, kInk);
      right_aligned("\u03C1 [1/m\u00B2]", bar_x0 - pad, bar_y + bar_h, kInk);
    } else {
      const std::string percent = format_number(100.0 * r.error_scale).append("%");
      centred(std::string("\u2212").append(percent), bar_x0, label_y, kInk);
      centred("0", 0.5f * (bar_x0 + bar_x1), label_y, kInk);
      centred(std::string("+").append(percent), bar_x1, label_y, kInk);
      right_aligned("(\u03C1 \u2212 \u03C1d) / \u03C1d", bar_x0 - pad, bar_y + bar_h, kInk);
    }
    hud.rect(bar_x0 - 1, bar_y - 1, bar_x1 + 1, bar_y, kInk);
    hud.rect(bar_x0 - 1, bar_y + bar_h, bar_x1 + 1, bar_y + bar_h + 1, kInk);
    hud.rect(bar_x0 - 1, bar_y, bar_x0, bar_y + bar_h, kInk);
    hud.rect(bar_x1, bar_y, bar_x1 + 1, bar_y + bar_h, kInk);
  }
  // Entrance and exit labels above their cross-sections, when those are in view.
  if (!scene_.tube.closed()) {
    auto label_end = [&](double l, const char* name, const Colour& ink) {
      const Vec2 p = view.to_pixel(scene_.tube.upper_wall(l));
      if (p.x() < area.x || p.x() > area.x + area.width || p.y() < area.y || p.y() > area.y + area.height) return;
      inside(name, static_cast<float>(p.x()), static_cast<float>(p.y()) - 0.4f * line, ink);
    };
    label_end(0.0, "entrance", kEntrance);
    label_end(scene_.tube.length(), "exit", kExit);
  }

  // The colour bar's gradient, then the bars' lines.
  if (r.layer != DensityLayer::None) {
    const float quad[] = {bar_x0, bar_y, bar_x1, bar_y, bar_x1, bar_y + bar_h,
                          bar_x0, bar_y, bar_x1, bar_y + bar_h, bar_x0, bar_y + bar_h};
    const Mat3 to_bar = {1.0f / (bar_x1 - bar_x0), 0, 0, 0, 0, 0, -bar_x0 / (bar_x1 - bar_x0), 0, 1};
    g.field.use();
    g.field.set("layer", 2);
    g.field.set_mat3("to_clip", pixels.data());
    g.field.set_mat3("to_field", to_bar.data());
    g.field.set("colour_map", 1);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_1D, g.maps[r.layer == DensityLayer::Error ? 1 : 0]);
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(g.bar_vao);
    glBindBuffer(GL_ARRAY_BUFFER, g.bar_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, 6);
  }
  g.draw_batch(hud, pixels);

  draw_texts(texts);
}

void FrameRenderer::draw_texts(const std::vector<Text>& texts) {
  Gpu& g = *gpu_;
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
  Gpu& g = *gpu_;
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

const Image& FrameRenderer::end_frame() {
  Gpu& g = *gpu_;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.resolve_fbo);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glFinish();
  const auto drawn = std::chrono::steady_clock::now();
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.resolve_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image_.rgba.data());
  const auto read = std::chrono::steady_clock::now();
  check_gl("reading the frame back");
  times_.frames += 1;
  times_.render += std::chrono::duration<double>(drawn - frame_start_).count();
  times_.readback += std::chrono::duration<double>(read - drawn).count();
  return image_;
}

double initial_density_scale(const Scene& scene, const State& state) {
  if (state.active.empty()) return 1.0;
  const double h = scene.controller.h;
  NeighborGrid grid;
  KernelNeighbours neighbours{&grid, 8.0 * h};
  grid.build(state.pos, state.active, 0.5 * neighbours.radius);
  std::vector<double> rho(static_cast<size_t>(state.pos.cols()), 0.0), scratch;
  Eigen::Matrix2Xd grad = Eigen::Matrix2Xd::Zero(2, state.pos.cols());
  kernel_density_at_robots(state.pos, state.active, h, neighbours, 1, rho, grad, scratch);
  double peak = 0.0;
  for (int i : state.active) peak = std::max(peak, rho[static_cast<size_t>(i)]);
  return 1.25 * peak;
}

}  // namespace tubeswarm

// The frame renderer's GPU resources (framebuffers, the density field, textures, vertex arrays, shaders)
// and the CPU-side batches of triangles its layers fill: what tube_layer.cpp, robot_layer.cpp and hud.cpp
// draw with. Private to the renderer.
#pragma once

#include <numbers>
#include <vector>

#include "engine/scene.hpp"
#include "render/camera.hpp"
#include "render/density_grid.hpp"
#include "render/font.hpp"
#include "render/gl.hpp"
#include "render/palette.hpp"
#include "render/shader_program.hpp"

namespace tubeswarm {

namespace frame {

inline constexpr GLsizei kInstanceStride = 2 * sizeof(float) + 4;  // per robot: centre (2 floats) + fill (4 bytes)

inline constexpr double kInteriorTolerance = 0.25;  // [px] the interior strip's edges from the wall vertices
inline constexpr size_t kInteriorRun = 64;           // most wall vertices one strip quad may span
inline constexpr int kShapeFloats = 9;  // per vertex: x, y, r, g, b, a and three edge distances
inline constexpr float kHardEdge = 1e4f;  // [px] an edge distance that never softens: fills, pixel rectangles

// Triangles with one colour per vertex, collected on the CPU and drawn in one call. Lines are anti-aliased
// by shape.frag, not by multisampling: each vertex carries its signed distance in pixels (inside positive)
// to up to three edges of its shape, and the quads are grown by one pixel so that the ramp fits.
struct Batch {
  std::vector<float> v;  // kShapeFloats per vertex
  double pixel = 1.0;    // one pixel in the batch's units: [m] for world geometry, 1 for frame pixels

  void clear(double pixel_size = 1.0) {
    v.clear();
    pixel = pixel_size;
  }
  void vertex(const Vec2& p, const Colour& c, float e0 = kHardEdge, float e1 = kHardEdge, float e2 = kHardEdge) {
    const size_t at = v.size();
    v.resize(at + kShapeFloats);
    float* o = v.data() + at;
    o[0] = static_cast<float>(p.x());
    o[1] = static_cast<float>(p.y());
    o[2] = c.r;
    o[3] = c.g;
    o[4] = c.b;
    o[5] = c.a;
    o[6] = e0;
    o[7] = e1;
    o[8] = e2;
  }
  // A filled triangle with hard edges (a shape's inside, or a pixel-aligned box).
  void triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Colour& k) {
    vertex(a, k);
    vertex(b, k);
    vertex(c, k);
  }
  // A triangle with all three edges anti-aliased: grown by a pixel along each edge's outward normal
  // (the corner moves by the miter pad (n_a + n_b) / (1 + n_a . n_b)), each vertex with its distances
  // to the three edges' lines, which are affine and so interpolate exactly.
  void soft_triangle(const Vec2& a, const Vec2& b, const Vec2& c, const Colour& k) {
    const Vec2 p[3] = {a, b, c};
    const double orient = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (orient == 0.0) return;
    Vec2 out[3];  // outward unit normal of edge j, from p[j] to p[j + 1]
    for (int j = 0; j < 3; ++j) {
      const Vec2 d = (p[(j + 1) % 3] - p[j]).normalized();
      out[j] = orient > 0.0 ? Vec2(d.y(), -d.x()) : Vec2(-d.y(), d.x());
    }
    for (int i = 0; i < 3; ++i) {
      const Vec2& na = out[(i + 2) % 3];
      const Vec2& nb = out[i];
      const Vec2 q = p[i] + pixel * (na + nb) / (1.0 + na.dot(nb));
      float e[3];
      for (int j = 0; j < 3; ++j) e[j] = static_cast<float>(out[j].dot(p[j] - q) / pixel);
      vertex(q, k, e[0], e[1], e[2]);
    }
  }
  void quad(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, const Colour& k) {
    triangle(a, b, c, k);
    triangle(a, c, d, k);
  }
  // A band from a to b of `width`, its two long sides anti-aliased; its ends stay hard, so that the
  // pieces of a polyline meet without a seam.
  void segment(const Vec2& a, const Vec2& b, double width, const Colour& k) {
    const Vec2 d = b - a;
    const double n = d.norm();
    if (n <= 0.0) return;
    const Vec2 side = Vec2(-d.y(), d.x()) / n;
    band(a, b, side, width, k);
  }
  void polyline(const std::vector<Vec2>& p, double width, const Colour& k) {
    for (size_t i = 1; i < p.size(); ++i) segment(p[i - 1], p[i], width, k);
  }
  void rect(double x0, double y0, double x1, double y1, const Colour& k) {
    quad({x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, k);
  }
  // A ring of `segments` bands between radius - width / 2 and radius + width / 2 around c, both rims
  // anti-aliased.
  void ring(const Vec2& c, double radius, double width, const Colour& k, int segments) {
    const double step = 2.0 * std::numbers::pi / segments;
    const float w = static_cast<float>(width / pixel);
    const double inner = radius - 0.5 * width - pixel, outer = radius + 0.5 * width + pixel;
    for (int s = 0; s < segments; ++s) {
      const Vec2 a(std::cos(s * step), std::sin(s * step)), b(std::cos((s + 1) * step), std::sin((s + 1) * step));
      const Vec2 ai = c + inner * a, ao = c + outer * a, bo = c + outer * b, bi = c + inner * b;
      // e0: inside the inner rim, e1: inside the outer rim.
      vertex(ai, k, -1.0f, w + 1.0f);
      vertex(ao, k, w + 1.0f, -1.0f);
      vertex(bo, k, w + 1.0f, -1.0f);
      vertex(ai, k, -1.0f, w + 1.0f);
      vertex(bo, k, w + 1.0f, -1.0f);
      vertex(bi, k, -1.0f, w + 1.0f);
    }
  }

 private:
  // The quad of a segment from a to b, `side` its unit normal, grown by a pixel on both sides.
  void band(const Vec2& a, const Vec2& b, const Vec2& side, double width, const Colour& k) {
    const float w = static_cast<float>(width / pixel);
    const Vec2 grow = side * (0.5 * width + pixel);
    // e0: inside the + side's edge, e1: inside the - side's edge.
    vertex(a + grow, k, -1.0f, w + 1.0f);
    vertex(a - grow, k, w + 1.0f, -1.0f);
    vertex(b - grow, k, w + 1.0f, -1.0f);
    vertex(a + grow, k, -1.0f, w + 1.0f);
    vertex(b - grow, k, w + 1.0f, -1.0f);
    vertex(b + grow, k, -1.0f, w + 1.0f);
  }
};

struct FrameGpu {
  // Every resource of frames of width x height for `scene`, with at most `max_samples` samples a pixel.
  FrameGpu(const Scene& scene, int width, int height, const Font& font, int max_samples);
  ~FrameGpu();
  FrameGpu(const FrameGpu&) = delete;
  FrameGpu& operator=(const FrameGpu&) = delete;
  void draw_batch(const Batch& b, const Mat3& to_clip);

  ShaderProgram shape, disc, field, text;
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_stencil = 0, resolve_fbo = 0, resolve_colour = 0;
  GLuint field_fbo = 0, field_texture = 0;
  int field_width = 0, field_height = 0;
  int field_nx = 0, field_ny = 0;  // the corner of the field the last splat filled, over field_seen
  Bounds field_seen{};
  GLuint maps[2] = {0, 0};  // 1D textures of ColourMap::Density and ColourMap::Error
  GLuint glyph_texture = 0;
  GLuint shape_vao = 0, shape_vbo = 0;
  GLuint disc_vao = 0, corner_vbo = 0, instance_vbo = 0;
  GLuint interior_vao = 0, interior_vbo = 0;
  GLsizei interior_vertices = 0;
  struct InteriorSection {
    double l, r_c;      // [m]
    Vec2 lower, upper;  // [m] the cross-section's ends on the walls
  };
  std::vector<InteriorSection> sections;  // at every wall vertex's l
  double interior_pixel = 0.0;            // [m] the pixel the strip in interior_vbo was fitted for
  // Uploads the strip of the fewest sections that keeps within kInteriorTolerance of `pixel` [m].
  void fit_interior(double pixel);
  GLuint bar_vao = 0, bar_vbo = 0;
  GLuint text_vao = 0, text_vbo = 0;
  int samples = 1;

  Batch under, over, arrows, hud;  // world geometry under and over the robots; velocity arrows; HUD pixels
  std::vector<unsigned char> instances;  // per robot: centre (2 floats) + fill (4 bytes)
  DensityGrid density;  // the density field when the CPU computes it
  std::vector<GlyphQuad> quads;
  std::vector<float> text_vertices;

 private:
  void make_frame_buffers(int width, int height, int wanted_samples, int max_samples);
  void make_field(int width, int height);
  void make_textures(const Font& font);
  void make_vertex_arrays();
  void make_interior(const Scene& scene);
};

}  // namespace frame

}  // namespace tubeswarm

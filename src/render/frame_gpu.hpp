// The frame renderer's GPU resources (framebuffers, the density field, textures, vertex arrays, shaders)
// and the CPU-side batches of triangles its layers fill: what tube_layer.cpp, robot_layer.cpp and hud.cpp
// draw with. Private to the renderer.
#pragma once

#include <numbers>
#include <vector>

#include "engine/scene.hpp"
#include "render/camera.hpp"
#include "render/font.hpp"
#include "render/gl.hpp"
#include "render/palette.hpp"
#include "render/shader_program.hpp"

namespace tubeswarm {

namespace frame {

inline constexpr GLsizei kInstanceStride = 2 * sizeof(float) + 4;  // per robot: centre (2 floats) + fill (4 bytes)

// Triangles with one colour per vertex, collected on the CPU and drawn in one call.
struct Batch {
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

struct FrameGpu {
  // Every resource of frames of width x height for `scene`, with at most `max_samples` samples a pixel.
  FrameGpu(const Scene& scene, int width, int height, const Font& font, int max_samples);
  ~FrameGpu();
  FrameGpu(const FrameGpu&) = delete;
  FrameGpu& operator=(const FrameGpu&) = delete;
  void draw_batch(const Batch& b, const Mat3& to_clip);

  ShaderProgram shape, disc, kernel, field, text;
  GLuint msaa_fbo = 0, msaa_colour = 0, msaa_stencil = 0, resolve_fbo = 0, resolve_colour = 0;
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

  Batch under, over, arrows, hud;  // world geometry under and over the robots; velocity arrows; HUD pixels
  std::vector<unsigned char> instances;  // per robot: centre (2 floats) + fill (4 bytes)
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

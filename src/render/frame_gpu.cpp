#include "render/frame_gpu.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "render/gl_context.hpp"

namespace tubeswarm::frame {

namespace {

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

FrameGpu::FrameGpu(const Scene& scene, int width, int height, const Font& font, int max_samples) {
  shape = ShaderProgram("shape.vert", "shape.frag");
  disc = ShaderProgram("disc.vert", "disc.frag");
  field = ShaderProgram("field.vert", "field.frag");
  text = ShaderProgram("text.vert", "text.frag");

  make_frame_buffers(width, height, scene.render.samples, max_samples);
  make_field(width, height);
  make_textures(font);
  make_vertex_arrays();
  make_interior(scene);
  glBindVertexArray(0);
  check_gl("setting up the renderer");
}

FrameGpu::~FrameGpu() {
  const GLuint framebuffers[] = {msaa_fbo, resolve_fbo, field_fbo};
  glDeleteFramebuffers(3, framebuffers);
  const GLuint renderbuffers[] = {msaa_colour, msaa_stencil};
  glDeleteRenderbuffers(2, renderbuffers);
  const GLuint textures[] = {resolve_colour, field_texture, maps[0], maps[1], glyph_texture};
  glDeleteTextures(5, textures);
  const GLuint arrays[] = {shape_vao, disc_vao, interior_vao, bar_vao, text_vao};
  glDeleteVertexArrays(5, arrays);
  const GLuint buffers[] = {shape_vbo, corner_vbo, instance_vbo, interior_vbo, bar_vbo, text_vbo};
  glDeleteBuffers(6, buffers);
}

void FrameGpu::draw_batch(const Batch& b, const Mat3& to_clip) {
  if (b.v.empty()) return;
  shape.use();
  shape.set_mat3("to_clip", to_clip.data());
  glBindVertexArray(shape_vao);
  glBindBuffer(GL_ARRAY_BUFFER, shape_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(b.v.size() * sizeof(float)), b.v.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(b.v.size() / kShapeFloats));
}

// The frame: a multisampled colour buffer, resolved into a single-sampled one that is read back.
void FrameGpu::make_frame_buffers(int width, int height, int wanted_samples, int max_samples) {
  samples = std::min(wanted_samples, max_samples);
  glGenFramebuffers(1, &msaa_fbo);
  glGenRenderbuffers(1, &msaa_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_RGBA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour);
  // The stencil marks the tube's interior, so that velocity arrows stop at the walls.
  glGenRenderbuffers(1, &msaa_stencil);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_stencil);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples > 1 ? samples : 0, GL_DEPTH24_STENCIL8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, msaa_stencil);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL cannot render " + std::to_string(width) + "x" + std::to_string(height) +
                             " frames with " + std::to_string(samples) + " samples");
  glGenFramebuffers(1, &resolve_fbo);
  glGenTextures(1, &resolve_colour);
  glBindTexture(GL_TEXTURE_2D, resolve_colour);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, resolve_colour, 0);

}

// The density field: one float per texel, uploaded from density_grid.cpp.
void FrameGpu::make_field(int width, int height) {
  field_width = width;
  field_height = height;
  glGenFramebuffers(1, &field_fbo);
  glGenTextures(1, &field_texture);
  glBindTexture(GL_TEXTURE_2D, field_texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, width, height, 0, GL_RED, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindFramebuffer(GL_FRAMEBUFFER, field_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, field_texture, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OpenGL cannot render into a float texture");

}

// The colour maps and the font's glyph atlas.
void FrameGpu::make_textures(const Font& font) {
  maps[0] = colour_map_texture(ColourMap::Density);
  maps[1] = colour_map_texture(ColourMap::Error);

  glGenTextures(1, &glyph_texture);
  glBindTexture(GL_TEXTURE_2D, glyph_texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, font.atlas_width(), font.atlas_height(), 0, GL_RED, GL_UNSIGNED_BYTE,
               font.atlas().data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

}

// Shapes, robots (a unit quad's corners, per instance a centre and a fill), the colour bar and text.
void FrameGpu::make_vertex_arrays() {
  // Shapes: x, y, r, g, b, a, and three edge distances.
  vertex_array(shape_vao, shape_vbo);
  float_attribute(0, 2, kShapeFloats * sizeof(float), 0);
  float_attribute(1, 4, kShapeFloats * sizeof(float), 2 * sizeof(float));
  float_attribute(2, 3, kShapeFloats * sizeof(float), 6 * sizeof(float));

  // Robots: a unit quad's corners, and per instance a centre and a fill colour.
  const float corners[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
  glGenBuffers(1, &corner_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, corner_vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glGenBuffers(1, &instance_vbo);
  glGenVertexArrays(1, &disc_vao);
  glBindVertexArray(disc_vao);
  glBindBuffer(GL_ARRAY_BUFFER, corner_vbo);
  float_attribute(0, 2, 2 * sizeof(float), 0);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  float_attribute(1, 2, kInstanceStride, 0);
  glVertexAttribDivisor(1, 1);
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, kInstanceStride, reinterpret_cast<const void*>(2 * sizeof(float)));
  glVertexAttribDivisor(2, 1);

  // The colour bar: a quad in pixels through the field shader's layer 2 (attributes 1 and 2 unused).
  vertex_array(bar_vao, bar_vbo);
  float_attribute(0, 2, 2 * sizeof(float), 0);

  // Text: x, y, u, v.
  vertex_array(text_vao, text_vbo);
  float_attribute(0, 2, 4 * sizeof(float), 0);
  float_attribute(1, 2, 4 * sizeof(float), 2 * sizeof(float));
}

// The tube's interior: a strip of cross-sections, each vertex with its l and r_c(l), at the l of every
// vertex of either wall polyline (which follow the walls to 1e-4 m). fit_interior draws a subset of them.
void FrameGpu::make_interior(const Scene& scene) {
  const Tube& tube = scene.tube;
  std::vector<double> ls(scene.walls.upper_l());
  ls.insert(ls.end(), scene.walls.lower_l().begin(), scene.walls.lower_l().end());
  if (tube.closed()) ls.push_back(tube.length());
  std::sort(ls.begin(), ls.end());
  ls.erase(std::unique(ls.begin(), ls.end(), [](double a, double b) { return b - a < 1e-9; }), ls.end());
  for (double l : ls) {
    const Tube::SectionEnds ends = tube.section_ends(l);
    sections.push_back({l, tube.r_c(l).value, ends.lower, ends.upper});
  }
  vertex_array(interior_vao, interior_vbo);
  float_attribute(0, 2, 4 * sizeof(float), 0);
  float_attribute(1, 1, 4 * sizeof(float), 2 * sizeof(float));
  float_attribute(2, 1, 4 * sizeof(float), 3 * sizeof(float));
}

namespace {

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double n = d.squaredNorm();
  const double t = n > 0.0 ? std::clamp((p - a).dot(d) / n, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

}  // namespace

// Every pixel of a sliver triangle is an edge pixel, and each triangle costs llvmpipe its set-up and binning:
// the strip keeps only the cross-sections needed for its edges to stay within kInteriorTolerance pixels of
// every wall vertex, which the walls, drawn over them kWallWidth wide, hide. Rebuilt when the view zooms in
// past 0.8 times or out past 2 times the pixel it was built for.
void FrameGpu::fit_interior(double pixel) {
  if (interior_pixel > 0.0 && pixel >= 0.8 * interior_pixel && pixel <= 2.0 * interior_pixel) return;
  interior_pixel = pixel;
  const double tol = kInteriorTolerance * pixel;
  const size_t n = sections.size();
  std::vector<size_t> kept = {0};
  auto chord_fits = [&](size_t a, size_t c) {
    for (size_t m = a + 1; m < c; ++m)
      if (distance_to_segment(sections[m].lower, sections[a].lower, sections[c].lower) > tol ||
          distance_to_segment(sections[m].upper, sections[a].upper, sections[c].upper) > tol)
        return false;
    return true;
  };
  for (size_t a = 0; a + 1 < n;) {
    size_t b = a + 1;
    while (b + 1 < n && b + 1 - a <= kInteriorRun && chord_fits(a, b + 1)) ++b;
    kept.push_back(b);
    a = b;
  }
  std::vector<float> strip;
  strip.reserve(kept.size() * 8);
  for (size_t k : kept) {
    const InteriorSection& s = sections[k];
    for (const Vec2& p : {s.lower, s.upper})
      strip.insert(strip.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(s.l),
                                 static_cast<float>(s.r_c)});
  }
  interior_vertices = static_cast<GLsizei>(strip.size() / 4);
  glBindBuffer(GL_ARRAY_BUFFER, interior_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(strip.size() * sizeof(float)), strip.data(), GL_STATIC_DRAW);
}

}  // namespace tubeswarm::frame

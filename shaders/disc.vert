#version 450 core
// One robot per instance: a quad around its body, a disc of radius body_radius (r_s by default).
layout(location = 0) in vec2 corner;   // (+-1, +-1)
layout(location = 1) in vec2 centre;   // [m]
layout(location = 2) in vec4 fill;
uniform mat3 to_clip;
uniform float radius;                  // body_radius [m]
uniform float pixels_per_metre;
out vec2 v_offset;                     // [px] from the disc's centre
out vec4 v_fill;
void main() {
  float r = radius + 1.5 / pixels_per_metre;  // room for the anti-aliased edge
  v_offset = corner * r * pixels_per_metre;
  v_fill = fill;
  gl_Position = vec4((to_clip * vec3(centre + corner * r, 1.0)).xy, 0.0, 1.0);
}

#version 450 core
// Fill, then an outline of `outline_width` pixels, then a one-pixel anti-aliased edge.
in vec2 v_offset;
in vec4 v_fill;
uniform float radius;
uniform float pixels_per_metre;
uniform float outline_width;           // [px]
uniform vec4 outline;
out vec4 colour;
void main() {
  float r = radius * pixels_per_metre;
  float d = length(v_offset);
  float coverage = clamp(r - d + 0.5, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  float ring = clamp(d - (r - outline_width) + 0.5, 0.0, 1.0);
  vec4 c = mix(v_fill, outline, ring);
  colour = vec4(c.rgb, c.a * coverage);
}

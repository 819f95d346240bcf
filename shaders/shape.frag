#version 450 core
// Analytic anti-aliasing: a pixel's coverage of a half-plane is its distance d to the edge, ramped over one
// pixel, clamp(d + 0.5, 0, 1); the shape is the intersection of up to three, so the coverages' excess over
// full, c0 + c1 + c2 - 2, also thins a line narrower than a pixel (its width in pixels at the centre).
in vec4 v_colour;
in vec3 v_edge;
out vec4 colour;
void main() {
  vec3 c = clamp(v_edge + 0.5, 0.0, 1.0);
  float coverage = clamp(c.x + c.y + c.z - 2.0, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  colour = vec4(v_colour.rgb, v_colour.a * coverage);
}

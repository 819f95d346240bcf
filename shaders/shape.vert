#version 450 core
// Flat-coloured triangles: the tube, its walls and marks, arrows, the HUD's boxes.
layout(location = 0) in vec2 position;  // world metres or frame pixels, as `to_clip` expects
layout(location = 1) in vec4 colour;
layout(location = 2) in vec3 edge;      // [px] signed distances to the shape's soft edges, inside positive
uniform mat3 to_clip;
out vec4 v_colour;
out vec3 v_edge;
void main() {
  v_colour = colour;
  v_edge = edge;
  gl_Position = vec4((to_clip * vec3(position, 1.0)).xy, 0.0, 1.0);
}

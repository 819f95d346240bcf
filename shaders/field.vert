#version 450 core
// The tube's interior as a strip of cross-sections; each vertex knows its l and r_c(l).
layout(location = 0) in vec2 position;  // [m]
layout(location = 1) in float l;        // [m]
layout(location = 2) in float r_c;      // [m]
uniform mat3 to_clip;
uniform mat3 to_field;                  // world -> field texture coordinates
out vec2 v_field;
out float v_l;
out float v_r_c;
void main() {
  v_field = (to_field * vec3(position, 1.0)).xy;
  v_l = l;
  v_r_c = r_c;
  gl_Position = vec4((to_clip * vec3(position, 1.0)).xy, 0.0, 1.0);
}

#version 450 core
// One Gaussian kernel of the KDE per robot (model.md section 4), splatted into a float field.
layout(location = 0) in vec2 corner;   // (+-1, +-1)
layout(location = 1) in vec2 centre;   // p_j [m]
uniform mat3 to_clip;
uniform float reach;                   // [m] half-size of the quad: kernels are cut there
out vec2 v_offset;                     // [m] p - p_j
void main() {
  v_offset = corner * reach;
  gl_Position = vec4((to_clip * vec3(centre + v_offset, 1.0)).xy, 0.0, 1.0);
}

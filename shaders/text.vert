#version 450 core
// Glyph quads of the HUD, in frame pixels, textured from the FreeType atlas.
layout(location = 0) in vec2 position;  // [px]
layout(location = 1) in vec2 atlas;     // atlas texel coordinates, normalised
uniform mat3 to_clip;
out vec2 v_atlas;
void main() {
  v_atlas = atlas;
  gl_Position = vec4((to_clip * vec3(position, 1.0)).xy, 0.0, 1.0);
}

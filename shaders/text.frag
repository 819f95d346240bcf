#version 450 core
// The atlas holds each glyph's coverage, rendered anti-aliased by FreeType.
in vec2 v_atlas;
uniform sampler2D glyphs;
uniform vec4 ink;
out vec4 colour;
void main() { colour = vec4(ink.rgb, ink.a * texture(glyphs, v_atlas).r); }

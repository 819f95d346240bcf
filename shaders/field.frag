#version 450 core
// A density layer through a colour map, inside the tube only.
//   layer 0: rho_hat / scale, sequential map.
//   layer 1: (rho_hat - rho_d) / rho_d over R_O, rho_d = r_c(l) / A (model.md section 3), diverging map
//            from -scale to +scale; outside R_O the tube's plain fill.
//   layer 2: the value of the colour bar, v_field.x in [0, 1].
//   layer 3: none, the tube's plain fill everywhere (no field is splatted for it).
in vec2 v_field;
in float v_l;
in float v_r_c;
uniform int layer;
uniform sampler2D field;
uniform sampler1D colour_map;
uniform float scale;
uniform float region_start;             // l_b [m]
uniform float region_length;            // l_f - l_b [m]
uniform float tube_length;              // L [m]
uniform int closed;                     // on a loop l wraps
uniform float A;                        // normaliser of rho_d [m^3]
uniform vec4 plain;                     // the tube's fill outside R_O
out vec4 colour;
void main() {
  if (layer == 2) {
    colour = texture(colour_map, v_field.x);
    return;
  }
  if (layer == 3) {
    colour = plain;
    return;
  }
  float rho = texture(field, v_field).r;
  if (layer == 0) {
    colour = texture(colour_map, clamp(rho / scale, 0.0, 1.0));
    return;
  }
  float along = v_l - region_start;
  if (closed != 0) along = mod(along, tube_length);
  if (along < 0.0 || along > region_length) {
    colour = plain;
    return;
  }
  float rho_d = v_r_c / A;
  float error = (rho - rho_d) / rho_d;
  colour = texture(colour_map, clamp(0.5 + 0.5 * error / scale, 0.0, 1.0));
}

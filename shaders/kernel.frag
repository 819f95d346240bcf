#version 450 core
// Added up by the blend stage: rho_hat(p) = 1/(2 pi N h^2) sum_j exp(-|p - p_j|^2 / (2 h^2)).
in vec2 v_offset;
uniform float bandwidth;               // h [m]
uniform float weight;                  // 1 / (2 pi N h^2) [1/m^2]
out float density;
void main() {
  density = weight * exp(-dot(v_offset, v_offset) / (2.0 * bandwidth * bandwidth));
}

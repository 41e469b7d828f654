#version 330 core
// Blinn-Phong: a key light, a weak fill from the opposite side so the unlit half keeps its
// shape, an ambient term and a white highlight.
in vec3 v_position_eye;
in vec3 v_normal_eye;

uniform vec4 u_colour;
uniform vec3 u_light_dir;  // toward the key light, eye space, unit
uniform bool u_orthographic;

out vec4 frag_colour;

void main() {
  vec3 n = normalize(v_normal_eye);
  vec3 to_eye = u_orthographic ? vec3(0.0, 0.0, 1.0) : normalize(-v_position_eye);
  float key = max(dot(n, u_light_dir), 0.0);
  float fill = max(dot(n, -u_light_dir), 0.0);
  vec3 h = normalize(u_light_dir + to_eye);
  float spec = key > 0.0 ? pow(max(dot(n, h), 0.0), 48.0) : 0.0;
  vec3 c = u_colour.rgb * (0.30 + 0.62 * key + 0.12 * fill) + vec3(0.22 * spec);
  frag_colour = vec4(min(c, vec3(1.0)), u_colour.a);
}

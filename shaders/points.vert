#version 330 core
// One prototype per instance: a screen-aligned quad of size_px around its position.
layout(location = 0) in vec2 a_corner;  // per vertex, in [-1, 1]^2
layout(location = 1) in vec3 a_point;   // per instance
layout(location = 2) in vec4 a_colour;  // per instance, from packed RGBA8

uniform mat4 u_view_projection;
uniform vec2 u_viewport;  // pixels
uniform float u_size_px;

out vec2 v_corner;
out vec4 v_colour;

void main() {
  vec4 c = u_view_projection * vec4(a_point, 1.0);
  // half the size in pixels is size / viewport in NDC
  c.xy += a_corner * (u_size_px / u_viewport) * c.w;
  gl_Position = c;
  v_corner = a_corner;
  v_colour = a_colour;
}

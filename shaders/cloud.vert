#version 330 core
// One prototype a vertex (GL_POINTS): a round sprite size_px across (its tick is drawn apart,
// tick.vert).
layout(location = 1) in vec3 a_point;
layout(location = 2) in vec4 a_colour;  // from packed RGBA8

uniform mat4 u_view_projection;
uniform float u_size_px;

out vec4 g_colour;

void main() {
  gl_Position = u_view_projection * vec4(a_point, 1.0);
  gl_PointSize = u_size_px;
  g_colour = a_colour;
}

#version 330 core
// One prototype a vertex (GL_POINTS): a round sprite size_px across, and for cloud.geom the
// end of its velocity tick.
layout(location = 1) in vec3 a_point;
layout(location = 2) in vec4 a_colour;  // from packed RGBA8
layout(location = 3) in vec3 a_velocity;

uniform mat4 u_view_projection;
uniform float u_tick_scale;
uniform float u_size_px;

out vec4 g_colour;
out vec4 g_tick_end;  // clip space

void main() {
  gl_Position = u_view_projection * vec4(a_point, 1.0);
  gl_PointSize = u_size_px;
  g_tick_end = u_view_projection * vec4(a_point + u_tick_scale * a_velocity, 1.0);
  g_colour = a_colour;
}

#version 330 core
// A line's end point; line.geom widens each segment to a quad of the given pixel width.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_colour;
layout(location = 2) in float a_width_px;

uniform mat4 u_view_projection;

out vec4 g_colour;
out float g_width_px;

void main() {
  gl_Position = u_view_projection * vec4(a_position, 1.0);
  g_colour = a_colour;
  g_width_px = a_width_px;
}

#version 330 core
// One end of a prototype's velocity tick (GL_LINES, two vertices a prototype, made on the
// CPU: a geometry shader making them cost about as much as the rest of the frame on llvmpipe).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_colour;  // from packed RGBA8

uniform mat4 u_view_projection;

out vec4 v_colour;

void main() {
  gl_Position = u_view_projection * vec4(a_position, 1.0);
  v_colour = a_colour;
}

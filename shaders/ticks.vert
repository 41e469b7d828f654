#version 330 core
// One velocity tick per instance: vertex 0 at the prototype, vertex 1 a step along v.
layout(location = 1) in vec3 a_point;     // per instance
layout(location = 2) in vec4 a_colour;    // per instance
layout(location = 3) in vec3 a_velocity;  // per instance

uniform mat4 u_view_projection;
uniform float u_tick_scale;

out vec4 v_colour;

void main() {
  float end = float(gl_VertexID % 2);
  gl_Position = u_view_projection * vec4(a_point + end * u_tick_scale * a_velocity, 1.0);
  v_colour = vec4(a_colour.rgb * 0.7, a_colour.a);
}

#version 330 core
// A unit primitive's vertex, scaled and posed by the model-view matrix; lit in eye space.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;  // inverse transpose of the model-view's 3x3

out vec3 v_position_eye;
out vec3 v_normal_eye;

void main() {
  vec4 p = u_model_view * vec4(a_position, 1.0);
  v_position_eye = p.xyz;
  v_normal_eye = u_normal_matrix * a_normal;
  gl_Position = u_projection * p;
}

#version 330 core
// A prototype's sprite: the point's square with its corners cut away.
in vec4 g_colour;
out vec4 frag_colour;

void main() {
  vec2 c = 2.0 * gl_PointCoord - 1.0;
  if (dot(c, c) > 1.0) discard;
  frag_colour = g_colour;
}

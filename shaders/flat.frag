#version 330 core
// The interpolated colour as it is (lines and ticks).
in vec4 v_colour;
out vec4 frag_colour;

void main() { frag_colour = v_colour; }

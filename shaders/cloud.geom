#version 330 core
// A prototype's velocity tick: a 1 px line from p to p + tick_scale v, a little darker than
// its sprite.
layout(points) in;
layout(line_strip, max_vertices = 2) out;

in vec4 g_colour[];
in vec4 g_tick_end[];

out vec4 v_colour;

void main() {
  v_colour = vec4(g_colour[0].rgb * 0.7, g_colour[0].a);
  gl_Position = gl_in[0].gl_Position;
  EmitVertex();
  gl_Position = g_tick_end[0];
  EmitVertex();
  EndPrimitive();
}

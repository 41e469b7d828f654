#version 330 core
// Rectangles and lines in their colour; text as the colour masked by the font atlas' alpha.
in vec2 v_uv;
in vec4 v_colour;

uniform sampler2D u_font;  // GL_R8 coverage

out vec4 frag_colour;

void main() {
  float coverage = v_uv.x < 0.0 ? 1.0 : texture(u_font, v_uv).r;
  frag_colour = vec4(v_colour.rgb, v_colour.a * coverage);
}

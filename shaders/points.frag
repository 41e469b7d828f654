#version 330 core
// A round point sprite: the quad's corners cut away.
in vec2 v_corner;
in vec4 v_colour;
out vec4 frag_colour;

void main() {
  if (dot(v_corner, v_corner) > 1.0) discard;
  frag_colour = v_colour;
}

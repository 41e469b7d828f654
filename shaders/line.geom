#version 330 core
// Thick lines (core GL caps glLineWidth at 1): each segment becomes a screen-space quad,
// width_px across and extended by half the width at both ends so strips join without gaps.
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;

in vec4 g_colour[];
in float g_width_px[];

uniform vec2 u_viewport;  // pixels

out vec4 v_colour;

void main() {
  vec4 p0 = gl_in[0].gl_Position;
  vec4 p1 = gl_in[1].gl_Position;
  // clip against the near plane (z = -w) so an end behind the eye does not flip the quad
  float d0 = p0.z + p0.w, d1 = p1.z + p1.w;
  if (d0 < 0.0 && d1 < 0.0) return;
  if (d0 < 0.0) p0 = mix(p0, p1, d0 / (d0 - d1));
  if (d1 < 0.0) p1 = mix(p1, p0, d1 / (d1 - d0));

  vec2 s0 = p0.xy / p0.w * 0.5 * u_viewport;
  vec2 s1 = p1.xy / p1.w * 0.5 * u_viewport;
  vec2 dir = s1 - s0;
  float len = length(dir);
  dir = len > 1e-4 ? dir / len : vec2(1.0, 0.0);
  vec2 side = vec2(-dir.y, dir.x);
  float half_width = 0.5 * max(g_width_px[0], 1.0);
  // pixel offsets -> clip offsets (scaled by w to undo the perspective divide)
  vec2 to_ndc = 2.0 / u_viewport;
  vec2 back = -dir * half_width * to_ndc, ahead = dir * half_width * to_ndc;
  vec2 across = side * half_width * to_ndc;

  v_colour = g_colour[0];
  gl_Position = vec4(p0.xy + (back - across) * p0.w, p0.zw);
  EmitVertex();
  gl_Position = vec4(p0.xy + (back + across) * p0.w, p0.zw);
  EmitVertex();
  v_colour = g_colour[1];
  gl_Position = vec4(p1.xy + (ahead - across) * p1.w, p1.zw);
  EmitVertex();
  gl_Position = vec4(p1.xy + (ahead + across) * p1.w, p1.zw);
  EmitVertex();
  EndPrimitive();
}

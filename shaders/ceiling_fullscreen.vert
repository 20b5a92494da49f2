#version 460
// Fill-rate ceiling: one triangle that covers the whole target (vertices 0, 1, 2 at (-1, -1),
// (3, -1), (-1, 3)), no vertex buffer.
void main() {
  const vec2 p = vec2(float((gl_VertexIndex & 1) << 2), float((gl_VertexIndex & 2) << 1)) - 1.0;
  gl_Position = vec4(p, 0.5, 1.0);
}

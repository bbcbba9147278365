#version 330 core
// One triangle covering the viewport at the far plane (window depth exactly 1), from
// gl_VertexID alone: drawn after the opaque meshes with depth test <=, it fills only the
// pixels no surface covers.
void main() {
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    gl_Position = vec4(corner * 2.0 - 1.0, 1.0, 1.0);
}

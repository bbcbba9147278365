#version 330 core
// The hull's visible back faces, in the outline colour (linear RGB).
uniform vec3 u_outline_color;

out vec4 f_color;

void main() {
    f_color = vec4(clamp(u_outline_color, 0.0, 1.0), 1.0);
}

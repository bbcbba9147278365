#version 330 core
// Lines are unlit and opaque: the interpolated colour, clamped as surfaces are.

in vec4 v_color;
out vec4 f_color;

void main() {
    f_color = vec4(clamp(v_color.rgb, 0.0, 1.0), 1.0);
}

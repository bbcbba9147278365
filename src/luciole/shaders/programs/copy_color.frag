#version 330 core
// A colour image copied as it is (into every sample of a multisampled target).

uniform sampler2D u_color;

out vec4 f_color;

void main() {
    f_color = texelFetch(u_color, ivec2(gl_FragCoord.xy), 0);
}

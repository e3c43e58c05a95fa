// GL renderer, G-buffer pass: world-space vertices (the scene is flattened) to the software
// renderer's projection, with image row 0 at the top (y flipped) and reversed depth.
#version 450
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_viewProjection;
uniform vec3 u_eye;
uniform vec3 u_forward;
layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec2 v_uv;
layout(location = 2) out float v_depth;

void main() {
  gl_Position = u_viewProjection * vec4(a_position, 1.0f);
  v_normal = a_normal;
  v_uv = a_uv;
  v_depth = dot(a_position - u_eye, u_forward);  // metres along the view axis
}

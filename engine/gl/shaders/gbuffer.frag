// GL renderer, G-buffer pass: the material (base colour x texture, emissive x texture, alpha
// cut-out) and the normal (flipped when a double-sided surface is seen from behind).
#version 450
layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec2 v_uv;
layout(location = 2) in float v_depth;
layout(binding = 0) uniform sampler2D u_baseTexture;
layout(binding = 1) uniform sampler2D u_emissiveTexture;
uniform vec4 u_baseColor;
uniform vec3 u_emissive;
uniform int u_hasBaseTexture;
uniform int u_hasEmissiveTexture;
uniform int u_alphaMask;
uniform float u_alphaCutoff;
layout(location = 0) out vec4 o_albedo;
layout(location = 1) out vec4 o_normal;
layout(location = 2) out vec4 o_emissive;
layout(location = 3) out float o_depth;

void main() {
  vec4 base = u_baseColor;
  if (u_hasBaseTexture != 0) base *= texture(u_baseTexture, v_uv);
  if (u_alphaMask != 0 && base.a < u_alphaCutoff) discard;
  vec3 emissive = u_emissive;
  if (u_hasEmissiveTexture != 0 && emissive != vec3(0.0f))
    emissive *= texture(u_emissiveTexture, v_uv).rgb;
  vec3 n = normalize(v_normal);
  o_albedo = vec4(base.rgb, 1.0f);
  o_normal = vec4(gl_FrontFacing ? n : -n, 0.0f);
  o_emissive = vec4(emissive, 0.0f);
  o_depth = v_depth;
}

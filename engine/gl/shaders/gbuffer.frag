// GL renderer, G-buffer pass: the material (engine/shaders/material.glsl, shared with the
// software renderer) and the normal (flipped when a double-sided surface is seen from behind).
#version 450
#extension GL_GOOGLE_include_directive : require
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
#include "material.glsl"

void main() {
  // Sampled unconditionally: texture() needs the derivatives of the whole 2x2 quad.
  vec4 base = materialBaseColor(u_baseColor, u_hasBaseTexture, texture(u_baseTexture, v_uv));
  if (u_alphaMask != 0 && !materialKeepsFragment(base.a, u_alphaCutoff)) discard;
  vec3 emissive = materialEmissive(u_emissive, u_hasEmissiveTexture,
                                   texture(u_emissiveTexture, v_uv).rgb);
  vec3 n = normalize(v_normal);
  o_albedo = vec4(base.rgb, 1.0f);
  o_normal = vec4(gl_FrontFacing ? n : -n, 0.0f);
  o_emissive = vec4(emissive, 0.0f);
  o_depth = v_depth;
}

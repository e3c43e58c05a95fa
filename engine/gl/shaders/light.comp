// GL renderer, light pass: engine/shaders/light_pass.glsl (the software renderer's light
// math, shared with its C++ reference) per pixel of the G-buffer, or the debug shadings.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_albedo;
layout(binding = 1) uniform sampler2D u_normal;
layout(binding = 2) uniform sampler2D u_emissive;
layout(binding = 3) uniform sampler2D u_depth;
layout(binding = 0, rgba32f) uniform writeonly image2D u_out;
// Per light, 4 vec4s as engine::detail::punctual_light_table lays them out.
layout(std430, binding = 0) readonly buffer Lights {
  vec4 lights[];
};
uniform int u_lightCount;
uniform int u_shading;  // engine::Shading: 0 lit, 1 unlit, 2 depth, 3 normal
uniform vec3 u_eye;
uniform vec3 u_forward;
uniform vec3 u_right;  // scaled by tan(fov / 2) x aspect
uniform vec3 u_up;     // scaled by tan(fov / 2)
uniform vec3 u_skyZenith;
uniform vec3 u_skyHorizon;
uniform vec3 u_ground;
uniform float u_ambient;
uniform float u_exposure;
#include "light_common.glsl"

int lightCount() {
  return u_lightCount;
}
PunctualLight lightAt(int i) {
  vec4 a = lights[4 * i];
  vec4 b = lights[4 * i + 1];
  vec4 c = lights[4 * i + 2];
  vec4 d = lights[4 * i + 3];
  return PunctualLight(int(a.x), a.yzw, b.xyz, c.xyz, b.w, c.w, d.x, d.y);
}
#include "light_pass.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(u_out);
  if (any(greaterThanEqual(p, size))) return;
  float depth = texelFetch(u_depth, p, 0).r;
  int sky = isinf(depth) ? 1 : 0;
  vec3 albedo = texelFetch(u_albedo, p, 0).rgb;
  vec3 normal = texelFetch(u_normal, p, 0).rgb;
  vec3 emissive = texelFetch(u_emissive, p, 0).rgb;
  vec3 colour;
  if (u_shading == 0) {
    // The view ray through the pixel centre, row 0 at the top, as the software renderer forms it.
    float ndcX = (float(p.x) + 0.5f) * (2.0f / float(size.x)) - 1.0f;
    float ndcY = 1.0f - 2.0f * (float(p.y) + 0.5f) / float(size.y);
    vec3 ray = u_forward + ndcX * u_right + ndcY * u_up;
    LightEnvironment env = LightEnvironment(u_skyZenith, u_skyHorizon, u_ground, u_ambient, u_exposure);
    colour = litPixel(u_eye, ray, sky != 0 ? 0.0f : depth, sky, albedo, normal, emissive, env);
  } else if (u_shading == 1) {
    colour = sky != 0 ? vec3(0.0f) : albedo + emissive;
  } else if (u_shading == 2) {
    colour = vec3(sky != 0 ? 0.0f : 1.0f / (1.0f + depth));
  } else {
    colour = sky != 0 ? vec3(0.0f) : normal * 0.5f + 0.5f;
  }
  imageStore(u_out, p, vec4(colour, depth));
}

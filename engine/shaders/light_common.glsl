// The renderer's light math, written once: valid GLSL 4.50 for the GL renderer's light pass
// (engine/gl) and, through engine/src/glsl.h (GLM), the C++ scalar reference
// (engine/src/light_reference.cpp) that the SIMD light pass (raster_simd.cpp) is tested
// against; light_pass.glsl is the per-pixel body on top of it. Lambert + energy-normalised Blinn-Phong with a 4 % dielectric specular,
// KHR_lights_punctual's falloff, hemispheric ambient, a sky gradient where nothing was drawn.
// Keep to the common subset: value parameters, f-suffixed literals, no swizzles.

const int kLightDirectional = 0;  // engine::LightType's order
const int kLightPoint = 1;
const int kLightSpot = 2;

// A light's per-frame constants.
struct PunctualLight {
  int type;
  vec3 position;
  vec3 direction;  // where the light travels
  vec3 color;
  float strength;   // intensity x exposure
  float invRange2;  // 1 / range^2, 0 when unlimited
  float cosOuter;
  float spotScale;  // 1 / (cos inner - cos outer)
};

PunctualLight makePunctualLight(int type, vec3 color, float intensity, vec3 position,
                                vec3 direction, float range, float innerCone, float outerCone,
                                float exposure) {
  float cosOuter = cos(outerCone);
  return PunctualLight(type, position, direction, color, intensity * exposure,
                       range > 0.0f ? 1.0f / (range * range) : 0.0f, cosOuter,
                       1.0f / max(1e-4f, cos(innerCone) - cosOuter));
}

struct LightEnvironment {
  vec3 skyZenith;
  vec3 skyHorizon;
  vec3 ground;
  float ambient;
  float exposure;
};

// Blinn-Phong with a dielectric's 4 % reflectance and exponent 64, energy-normalised.
float specularScale() {
  return 0.04f * (64.0f + 8.0f) / (8.0f * 3.14159265f);
}

// Radiance towards the viewer from one light on a surface at position with unit normal.
vec3 punctualRadiance(PunctualLight l, vec3 position, vec3 normal, vec3 toViewer, vec3 albedo) {
  vec3 toLight;
  float irradiance;
  if (l.type == kLightDirectional) {
    toLight = -l.direction;
    irradiance = l.strength;
  } else {
    vec3 d = l.position - position;
    float d2 = max(dot(d, d), 1e-8f);
    float invD = inversesqrt(d2);
    toLight = d * invD;
    // Inverse square, windowed to zero at the range (KHR_lights_punctual's advice).
    float falloff = l.strength * (invD * invD);
    float r2 = d2 * l.invRange2;
    if (l.invRange2 > 0.0f) falloff *= max(0.0f, 1.0f - r2 * r2);
    if (l.type == kLightSpot) {
      float a = clamp((-dot(toLight, l.direction) - l.cosOuter) * l.spotScale, 0.0f, 1.0f);
      falloff *= a * a;
    }
    irradiance = falloff;
  }
  float e = irradiance * max(0.0f, dot(normal, toLight));
  vec3 h = toLight + toViewer;
  float s = max(0.0f, dot(normal, h) * inversesqrt(max(dot(h, h), 1e-12f)));
  for (int i = 0; i < 6; ++i) s = s * s;  // the 64th power
  return l.color * (albedo * (e * 0.318309886f) + s * specularScale() * e);
}

// The sky behind everything, by the view ray's elevation (sine of the angle above the horizon).
vec3 skyRadiance(float elevation, LightEnvironment env) {
  vec3 above = sqrt(max(0.0f, elevation)) * (env.skyZenith - env.skyHorizon) + env.skyHorizon;
  vec3 below = sqrt(max(0.0f, -elevation)) * (env.ground - env.skyHorizon) + env.skyHorizon;
  return env.exposure * (elevation >= 0.0f ? above : below);
}

#include "light_reference.h"

#include <cmath>

#include "glsl.h"
#include "raster.h"

namespace engine::glsl {
namespace {
// The light pass's shader, its light buffer played by a vector.
struct LightShader {
  const std::vector<PunctualLight>& lights;
  int lightCount() const { return static_cast<int>(lights.size()); }
  PunctualLight lightAt(int i) const { return lights[static_cast<std::size_t>(i)]; }
#include "../shaders/light_pass.glsl"
};
}  // namespace
}  // namespace engine::glsl

namespace engine::detail {

namespace {
std::vector<glsl::PunctualLight> punctual_lights(const std::vector<Light>& lights, float exposure) {
  std::vector<glsl::PunctualLight> out;
  for (const Light& l : lights)
    out.push_back(glsl::makePunctualLight(static_cast<int>(l.type), l.color, l.intensity,
                                          l.position, l.direction, l.range, l.inner_cone,
                                          l.outer_cone, exposure));
  return out;
}
}  // namespace

std::vector<float> punctual_light_table(const std::vector<Light>& lights, float exposure) {
  std::vector<float> t;
  for (const glsl::PunctualLight& l : punctual_lights(lights, exposure)) {
    const float v[16] = {static_cast<float>(l.type),
                         l.position.x,
                         l.position.y,
                         l.position.z,
                         l.direction.x,
                         l.direction.y,
                         l.direction.z,
                         l.strength,
                         l.color.x,
                         l.color.y,
                         l.color.z,
                         l.invRange2,
                         l.cosOuter,
                         l.spotScale,
                         0.0f,
                         0.0f};
    t.insert(t.end(), v, v + 16);
  }
  return t;
}

glm::vec3 lit_pixel_reference(const LightPassInput& in, int px, int row, float depth,
                              const glm::vec3& albedo, const glm::vec3& normal,
                              const glm::vec3& emissive) {
  const std::vector<glsl::PunctualLight> lights =
      punctual_lights(in.lights ? *in.lights : std::vector<Light>{}, in.environment.exposure);
  const Environment& e = in.environment;
  const glsl::LightEnvironment env{e.sky_zenith, e.sky_horizon, e.ground, e.ambient, e.exposure};
  // The view ray through the pixel centre, as the SIMD light pass forms it.
  const float ndc_x =
      (static_cast<float>(px) + 0.5f) * (2.0f / static_cast<float>(in.width)) - 1.0f;
  const float ndc_y =
      1.0f - 2.0f * (static_cast<float>(row) + 0.5f) / static_cast<float>(in.height);
  const glm::vec3 ray = in.forward + ndc_x * in.right + ndc_y * in.up;
  glsl::LightShader shader{lights};
  const bool sky = std::isinf(depth);
  return shader.litPixel(in.camera_position, ray, sky ? 0.0f : depth, sky ? 1 : 0, albedo, normal,
                         emissive, env);
}

}  // namespace engine::detail

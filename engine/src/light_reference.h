// The light pass's scalar reference: engine/shaders/light.glsl compiled as C++, the same
// source as the GL renderer's light pass. The SIMD light pass is tested against it.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "engine/renderer.h"
#include "engine/scene.h"

namespace engine::detail {

struct LightPassInput;

// The lights' per-frame constants as light_common.glsl's makePunctualLight makes them, in the
// layout the GL light pass uploads: per light, 4 vec4s (type, position; direction, strength;
// colour, 1/range^2; cos outer, spot scale, 0, 0).
std::vector<float> punctual_light_table(const std::vector<Light>& lights, float exposure);

// Lit radiance of the pixel at (px, row) of in's image from its G-buffer values; depth is
// +inf where nothing was drawn (then the sky).
glm::vec3 lit_pixel_reference(const LightPassInput& in, int px, int row, float depth,
                              const glm::vec3& albedo, const glm::vec3& normal,
                              const glm::vec3& emissive);

}  // namespace engine::detail

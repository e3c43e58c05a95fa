// GLSL-compatibility prelude: lets the shared shader sources compile as C++ on GLM.
#pragma once

#include <glm/glm.hpp>

namespace postfx::glsl {
using glm::abs;
using glm::clamp;
using glm::cos;
using glm::exp;
using glm::max;
using glm::min;
using glm::mix;
using glm::sin;
using glm::vec2;
using glm::vec3;
using glm::vec4;

#include "../shaders/common.glsl"
}  // namespace postfx::glsl

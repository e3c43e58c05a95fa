// GLSL-compatibility prelude: lets the shared shader sources compile as C++ on GLM.
// common.glsl and sampling.glsl are namespace-level functions here; each pass's file
// (shaders/<pass>.glsl) is included inside a struct in passes.h whose members play the
// GL path's uniforms and texel fetches.
#pragma once

#include <glm/glm.hpp>

namespace postfx::glsl {
using glm::abs;
using glm::acos;
using glm::atan;
using glm::clamp;
using glm::cos;
using glm::exp;
using glm::floor;
using glm::isnan;
using glm::ivec2;
using glm::max;
using glm::min;
using glm::mix;
using glm::sin;
using glm::sqrt;
using glm::vec2;
using glm::vec3;
using glm::vec4;

// GLSL has no `inline`: give the functions internal linkage so each translation unit may
// include them, and do not warn about the ones a unit leaves unused.
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "../shaders/common.glsl"
#include "../shaders/sampling.glsl"
#pragma GCC diagnostic pop
}  // namespace
}  // namespace postfx::glsl

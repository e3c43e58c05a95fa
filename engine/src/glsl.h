// GLSL-compatibility prelude for the renderer's shared shader source (engine/shaders), on GLM:
// light_common.glsl and material.glsl as namespace-level functions; light_pass.glsl is included
// inside a struct whose members stand for the GL path's light buffer (light_reference.cpp). engine
// keeps its own prelude because postfx (which has one too) and engine do not depend on each other.
#pragma once

#include <glm/glm.hpp>

namespace engine::glsl {
using glm::clamp;
using glm::cos;
using glm::dot;
using glm::inversesqrt;
using glm::max;
using glm::sqrt;
using glm::vec3;
using glm::vec4;

namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "../shaders/light_common.glsl"
#include "../shaders/material.glsl"
#pragma GCC diagnostic pop
}  // namespace
}  // namespace engine::glsl

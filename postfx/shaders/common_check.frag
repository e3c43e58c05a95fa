// Build-time check that the shared math is valid GLSL 4.50 (glslangValidator), calling every
// function so each body is compiled (the passes' compute shaders are validated as they are
// embedded, postfx/gl).
#version 450
#extension GL_GOOGLE_include_directive : require
#include "common.glsl"

layout(location = 0) in vec4 v_in;
layout(location = 0) out vec4 out_color;

void main() {
  float coc = cocThinLensPx(v_in.x, 30.0f, 5.0f, 32.0f) + cocFocalRangePx(v_in.x, 5.0f, 2.0f, 32.0f);
  vec3 c = dofComposite(v_in.rgb, v_in.gbr, coc);
  float w = cocRadiusQuarterRes(coc) + sanitizeColor(v_in.y);
  vec2 k = circularComponent(v_in.w, 0.86f, 1.62f);
  vec2 yk = circularYWeights(k, 0.77f, 1.86f);
  out_color = vec4(c * w, yk.x + yk.y + gaussianWeight(v_in.w, 0.5f));
}

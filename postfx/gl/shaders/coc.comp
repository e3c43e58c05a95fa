// GL path, CoC pass: postfx/shaders/coc.glsl per full-res pixel. The parameters are one
// std140 block whose members are declared once, in coc_params.glsl, for the C++ side too.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D u_depth;
layout(binding = 0, r32f) uniform writeonly image2D u_out;
layout(std140, binding = 0) uniform CocParams {
#include "coc_params.glsl"
};
#include "common.glsl"
#include "coc.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(p, imageSize(u_out)))) return;
  imageStore(u_out, p, vec4(cocPixel(texelFetch(u_depth, p, 0).r)));
}

// The G-buffer's material values from a material's factors and its texture samples, written
// once: GLSL in engine/gl's G-buffer pass, C++ (engine/src/glsl.h) in the software renderer's
// per-pixel material path (renderer.cpp), against which its gathered SIMD path is tested.
// The samples themselves differ by nature: GL's trilinear filter with derivatives per 2x2 quad
// against the software renderer's analytic footprint.

// Base colour (rgb albedo, a coverage): the factor, times the texture's sample if it has one.
vec4 materialBaseColor(vec4 factor, int hasTexture, vec4 texel) {
  return hasTexture != 0 ? factor * texel : factor;
}

// Emissive: the factor, times the texture's rgb if it has one.
vec3 materialEmissive(vec3 factor, int hasTexture, vec3 texel) {
  return hasTexture != 0 ? factor * texel : factor;
}

// An alpha-masked fragment is kept at or above the cut-off (glTF's alphaCutoff).
bool materialKeepsFragment(float alpha, float cutoff) {
  return alpha >= cutoff;
}


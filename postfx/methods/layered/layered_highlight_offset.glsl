// ---- highlights: where a highlight lies within its quarter-res texel (layered_highlights.glsl).

// A highlight's place within its texel (quarter-res px from the texel's centre): the centroid
// of the luminance of its block's full-res pixels, what the downsample averages away. A light
// a pixel wide sits a quarter texel off the texel's centre, and a disc drawn from the centre
// would be half a pixel off the truth's all round its edge; a light straddling two texels
// gives each its own half's place, and a disc follows its light as it moves within a texel.
// Expects fullSize(), fullColor(ivec2) (the full-res colour).
vec2 layeredHighlightOffset(ivec2 p) {
  ivec2 size = fullSize();
  float sum = 0.0f;
  vec2 moment = vec2(0.0f);
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx) {
      ivec2 q = min(2 * p + ivec2(dx, dy), size - 1);
      float l = layeredLuminance(sanitizeColor3(fullColor(q)));
      sum += l;
      moment += l * vec2(float(dx) - 0.5f, float(dy) - 0.5f);
    }
  return sum > 0.0f ? 0.5f * moment / sum : vec2(0.0f);
}

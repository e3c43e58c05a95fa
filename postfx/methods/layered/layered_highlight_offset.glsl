// ---- highlights: where a highlight lies within its quarter-res texel (layered_highlights.glsl).

// A highlight's place within its texel (quarter-res px from the texel's centre): the centroid
// of the luminance of the full-res pixels of its block and the ring of pixels around it (4x4),
// within half a texel: what the downsample averages away. A light a pixel wide sits a quarter
// texel off the texel's centre, and a disc drawn from the centre would be half a pixel off the
// truth's all round its edge. The ring lets a small light straddling two texels give both its
// own centre, so their discs make one sharp edge, not two a texel apart; it reaches no
// further, so the texels of a wide light keep their own places. A disc follows its light as it
// moves within a texel.
// Expects fullSize(), fullColor(ivec2) (the full-res colour).
vec2 layeredHighlightOffset(ivec2 p) {
  ivec2 size = fullSize();
  float sum = 0.0f;
  vec2 moment = vec2(0.0f);
  for (int dy = -1; dy < 3; ++dy)
    for (int dx = -1; dx < 3; ++dx) {
      ivec2 q = clamp(2 * p + ivec2(dx, dy), ivec2(0), size - 1);
      float l = layeredLuminance(sanitizeColor3(fullColor(q)));
      sum += l;
      moment += l * vec2(float(dx) - 0.5f, float(dy) - 0.5f);
    }
  return sum > 0.0f ? clamp(0.5f * moment / sum, vec2(-0.5f), vec2(0.5f)) : vec2(0.0f);
}

// ---- gather, one quarter-res pixel: the near layer (rgb premultiplied, a its coverage) and
// the far layer (rgb; a 1 when gathered, 0 when filled from the background around,
// layeredHoleWeight).
// Expects halfSize(), halfTexel(ivec2) (rgb colour, w CoC), halfShare(ivec2) (the share of
// its block the texel stands for), pixelReach(ivec2) (the dilated
// tile reach, full-res px), u_rings, u_ringCount (1 + 4 u_rings (u_rings + 1) samples),
// ringPoint(int) (the unit disc's points, the centre first), u_lensInversion (1: discs
// before the focus plane turned 180 degrees, as a thin lens images them; 0: every disc upright,
// as a far one),
// u_catEye (layered_cateye.glsl), and aperture.glsl with its uniforms.

LayeredLayers layeredGatherPixel(ivec2 p) {
  vec4 centre = halfTexel(p);
  float reach = 0.5f * pixelReach(p);  // in quarter-res px
  LayeredLayers layers;
  layers.nearLayer = vec4(0.0f);
  layers.farLayer = vec4(vec3(centre), 1.0f);
  layers.nearCoc = 0.0f;
  if (reach < 0.25f) return layers;
  ivec2 size = halfSize();
  // A small disc is sampled texel by texel, over the square of every texel that can reach
  // the pixel (as far as reach + half a pixel): exact, and the same whatever the tile's reach
  // beyond that, since the texels it adds do not reach. A larger one takes the rings.
  int dense = int(floor(reach + 0.5f));
  int side = 2 * dense + 1;
  bool texels = side * side <= u_ringCount;
  int count = texels ? side * side : u_ringCount;
  float spacing = texels ? 1.0f : reach / float(u_rings);
  float area = texels ? 1.0f : layeredSampleArea(spacing);
  float unitArea = apertureArea();
  vec4 nearSum = vec4(0.0f);
  vec4 farSum = vec4(0.0f);
  vec4 holeSum = vec4(0.0f);
  float nearCocSum = 0.0f;
  for (int i = 0; i < count; ++i) {
    ivec2 q = texels ? p + ivec2(i % side - dense, i / side - dense)
                     : p + ivec2(floor(ringPoint(i) * reach + 0.5f));
    if (q.x < 0 || q.y < 0 || q.x >= size.x || q.y >= size.y) continue;
    vec4 s = halfTexel(q);
    vec2 clip = layeredCatEye(q);
    float d = apertureDistance(vec2(q - p), u_lensInversion != 0 && s.w < 0.0f, clip);
    float w = halfShare(q) * layeredSampleWeight(layeredReachRadius(s.w, centre.w, 0.25f), d, area,
                                                 spacing,
                                                 u_catEye == 0.0f ? unitArea
                                                                  : apertureClippedArea(clip));
    if (s.w <= -kLayeredNearMinCoc) {
      nearSum += w * vec4(vec3(s), 1.0f);
      nearCocSum += w * s.w;
    } else {
      farSum += w * vec4(vec3(s), 1.0f);
      holeSum += layeredHoleWeight(vec2(q - p), max(spacing, 1.0f)) * vec4(vec3(s), 1.0f);
    }
  }
  float alpha = min(nearSum.w, 1.0f);
  if (nearSum.w > 0.0f) {
    layers.nearLayer = vec4(vec3(nearSum) * (alpha / nearSum.w), alpha);
    layers.nearCoc = nearCocSum / nearSum.w;
  }
  if (farSum.w > 1e-6f)
    layers.farLayer = vec4(vec3(farSum) / farSum.w, 1.0f);
  else if (holeSum.w > 0.0f)
    layers.farLayer = vec4(vec3(holeSum) / holeSum.w, 0.0f);
  return layers;
}

// ---- a far highlight seen past the near layer, in aperture space.
// A thin lens takes the ray from a point through aperture point u (the unit disc) to the
// point's pinhole image plus R u, R its signed CoC radius (negative before the focus plane).
// The far highlight at texel `at` (radius R_h) reaches pixel p through u = (p - at) / R_h. At
// the near layer's depth that ray passes where a near point would image to p through the same
// u: its pinhole image x with x + R_n u = p, so x = p - R_n u. The highlight shows at p as far
// as the near texels around x leave that ray open. A near bar before a far light so cuts a
// strip out of the light's disc, narrower than the bar by R_h / (R_h + |R_n|) and moved towards
// the light's centre, where its opacity alone would dim the whole disc.
// Expects halfSize(), halfCocAt(ivec2) (the quarter-res CoC), halfShare(ivec2).

// Near texel q's cover (the share of its block its foreground stands for); 0 if not near.
float layeredNearTexelCover(ivec2 q) {
  q = clamp(q, ivec2(0), halfSize() - 1);
  return halfCocAt(q) <= -kLayeredNearMinCoc ? halfShare(q) : 0.0f;
}

// The near texels' cover at x (quarter-res px, texel centres at integers), bilinear.
float layeredNearCover(vec2 x) {
  vec2 b = floor(x);
  vec2 f = x - b;
  ivec2 q = ivec2(b);
  float top = mix(layeredNearTexelCover(q), layeredNearTexelCover(q + ivec2(1, 0)), f.x);
  float bottom =
      mix(layeredNearTexelCover(q + ivec2(0, 1)), layeredNearTexelCover(q + ivec2(1, 1)), f.x);
  return mix(top, bottom, f.y);
}

// How much of the far highlight at texel `at` (CoC coc) pixel p sees past the near layer.
// nearCoc, the near layer's CoC at p, is the first guess at the occluder's CoC; the CoC of the
// near texel that guess lands on, if it lands on one, the second.
float layeredHighlightVisibility(ivec2 p, ivec2 at, float coc, float nearCoc) {
  vec2 u = vec2(p - at) / max(abs(coc) * 0.25f, 0.5f);
  vec2 x = vec2(p) - (nearCoc * 0.25f) * u;
  ivec2 q = clamp(ivec2(floor(x + 0.5f)), ivec2(0), halfSize() - 1);
  float c = halfCocAt(q);
  if (c <= -kLayeredNearMinCoc) x = vec2(p) - (c * 0.25f) * u;
  return 1.0f - layeredNearCover(x);
}

// ---- downsample, one quarter-res pixel: the 2x2 block's foreground (its pixels within a
// tolerance of the block's nearest CoC) averaged, colour and CoC, with the share of the block
// it covers. A blurred bar's edge block is then half a bar, not a bar of half its CoC (which
// would spread its colour at four times the density), and a sharp subject's edge block stays
// sharp instead of spreading into the blurred wall beside it. The tolerance keeps a smooth
// surface's block whole: CoC there varies little within two pixels.
// Expects fullSize(), fullColorCoc(ivec2) (rgb, w CoC).
// Colour is sanitised here, as the shared downsample does (common.glsl's sanitizeColor).
vec4 layeredFullTexel(ivec2 p) {
  vec4 v = fullColorCoc(p);
  return vec4(sanitizeColor3(vec3(v)), v.w);
}

LayeredTexel layeredDownsamplePixel(ivec2 p) {
  ivec2 size = fullSize();
  ivec2 lo = 2 * p;
  ivec2 hi = min(lo + 1, size - 1);
  vec4 a = layeredFullTexel(lo);
  vec4 b = layeredFullTexel(ivec2(hi.x, lo.y));
  vec4 c = layeredFullTexel(ivec2(lo.x, hi.y));
  vec4 d = layeredFullTexel(hi);
  float front = min(min(a.w, b.w), min(c.w, d.w));
  float tolerance = max(2.0f, 0.5f * abs(front));
  vec4 sum = vec4(0.0f);
  float n = 0.0f;
  if (a.w <= front + tolerance) { sum += a; n += 1.0f; }
  if (b.w <= front + tolerance) { sum += b; n += 1.0f; }
  if (c.w <= front + tolerance) { sum += c; n += 1.0f; }
  if (d.w <= front + tolerance) { sum += d; n += 1.0f; }
  LayeredTexel t;
  t.colorCoc = sum / n;
  t.share = 0.25f * n;
  return t;
}

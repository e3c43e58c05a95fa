// ---- tiles: min and max signed CoC over one tile's full-res pixels.
// Expects fullSize(), fullCoc(ivec2).
vec2 layeredTilePixel(ivec2 tile) {
  ivec2 size = fullSize();
  ivec2 lo = tile * kLayeredTile;
  ivec2 hi = min(lo + kLayeredTile, size);
  float cmin = 0.0f;
  float cmax = 0.0f;
  for (int y = lo.y; y < hi.y; ++y)
    for (int x = lo.x; x < hi.x; ++x) {
      float c = fullCoc(ivec2(x, y));
      cmin = min(cmin, c);
      cmax = max(cmax, c);
    }
  return vec2(cmin, cmax);
}

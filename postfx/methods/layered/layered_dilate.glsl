// ---- dilate: the largest blur radius (full-res px) of any tile whose blur reaches this tile,
// its own included: every pixel of the tile may receive light from that far.
// Expects tileCount(), tileMinMax(ivec2), u_tileRadius (tiles to search either side).
float layeredDilatePixel(ivec2 tile) {
  ivec2 count = tileCount();
  float reach = 0.0f;
  for (int dy = -u_tileRadius; dy <= u_tileRadius; ++dy)
    for (int dx = -u_tileRadius; dx <= u_tileRadius; ++dx) {
      ivec2 t = tile + ivec2(dx, dy);
      if (t.x < 0 || t.y < 0 || t.x >= count.x || t.y >= count.y) continue;
      vec2 mm = tileMinMax(t);
      float r = 0.5f * max(-mm.x, mm.y);
      // The gap between the two tiles, in full-res px.
      vec2 gap = max(vec2(abs(dx), abs(dy)) - 1.0f, vec2(0.0f)) * float(kLayeredTile);
      if (gap.x * gap.x + gap.y * gap.y <= r * r) reach = max(reach, r);
    }
  return reach;
}

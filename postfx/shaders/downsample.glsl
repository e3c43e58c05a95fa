// Downsample pass, one quarter-res pixel: the 2x2 box of colour (rgb) and CoC (w); an odd
// last row or column is clamped to the edge. Expects: fullSize(), fullColorCoc(ivec2).
vec4 downsamplePixel(ivec2 p) {
  ivec2 size = fullSize();
  int x0 = 2 * p.x;
  int x1 = min(2 * p.x + 1, size.x - 1);
  int y0 = 2 * p.y;
  int y1 = min(2 * p.y + 1, size.y - 1);
  vec4 top = fullColorCoc(ivec2(x0, y0)) + fullColorCoc(ivec2(x1, y0));
  vec4 bottom = fullColorCoc(ivec2(x0, y1)) + fullColorCoc(ivec2(x1, y1));
  return (top + bottom) * 0.25f;
}

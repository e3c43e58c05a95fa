// Downsample pass, one quarter-res pixel: the 2x2 box of colour (rgb) and CoC (w); an odd
// last row or column is clamped to the edge. Colour is sanitised here (common.glsl's
// sanitizeColor) so no method's blur ever sees NaN or inf. Expects: fullSize(),
// fullColorCoc(ivec2).
vec4 sanitizedColorCoc(ivec2 p) {
  vec4 v = fullColorCoc(p);
  return vec4(sanitizeColor3(vec3(v.x, v.y, v.z)), v.w);
}

vec4 downsamplePixel(ivec2 p) {
  ivec2 size = fullSize();
  int x0 = 2 * p.x;
  int x1 = min(2 * p.x + 1, size.x - 1);
  int y0 = 2 * p.y;
  int y1 = min(2 * p.y + 1, size.y - 1);
  vec4 top = sanitizedColorCoc(ivec2(x0, y0)) + sanitizedColorCoc(ivec2(x1, y0));
  vec4 bottom = sanitizedColorCoc(ivec2(x0, y1)) + sanitizedColorCoc(ivec2(x1, y1));
  return (top + bottom) * 0.25f;
}

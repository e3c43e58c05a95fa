// The layered method's cat-eye (aperture.glsl's clip): the offset of the barrel's circle for a
// disc centred at quarter-res texel q, u_catEye (a fraction) at the frame's corners and in proportion to
// the distance from the frame's centre, in aperture coordinates (y up). 0 when it is off.
// Expects halfSize(), u_catEye.
vec2 layeredCatEye(ivec2 q) {
  if (u_catEye == 0.0f) return vec2(0.0f);
  vec2 size = vec2(halfSize());
  vec2 c = vec2(q) + 0.5f - 0.5f * size;
  float corner = 0.5f * sqrt(size.x * size.x + size.y * size.y);
  return (u_catEye / corner) * vec2(c.x, -c.y);
}

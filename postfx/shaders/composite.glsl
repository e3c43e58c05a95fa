// Composite pass, one full-res pixel: the blurred quarter-res image upsampled bilinearly and
// mixed over the sharp pixel by the full-res CoC's blend factor. Expects: sharpColor(ivec2),
// fullCoc(ivec2), blurredSize(), blurredTexel(ivec2) (rgb).
vec3 compositePixel(ivec2 p) {
  // The full-res pixel centre sits a quarter of a quarter-res pixel before (even) or after
  // (odd) the centre of quarter-res pixel p / 2.
  vec2 offset = vec2((p.x & 1) != 0 ? 0.25f : -0.25f, (p.y & 1) != 0 ? 0.25f : -0.25f);
  BilinearTaps t = bilinearTaps(p / 2, offset, blurredSize());
  vec3 blurred = bilinearBlend(blurredTexel(t.lo), blurredTexel(ivec2(t.hi.x, t.lo.y)),
                               blurredTexel(ivec2(t.lo.x, t.hi.y)), blurredTexel(t.hi), t.f);
  // The sharp pixel is sanitised too: mix() would turn its NaN into NaN even at full blur.
  return dofComposite(sanitizeColor3(sharpColor(p)), blurred, fullCoc(p));
}

// ---- composite, one full-res pixel: the near layer over the background, which is the sharp
// pixel, the full-res gather where the blur is slight, the far layer, or under a pixel of the
// near layer itself what it hides (layeredBehindNearPixel).
// Expects fullSize(), fullCoc(ivec2), sharpColor(ivec2), pixelReach(ivec2) (by full-res
// pixel), halfSize(), nearTexel(ivec2) (rgba), farTexel(ivec2) (rgb), halfCoc(ivec2)
// (quarter-res).
// The quarter-res texels around a full-res pixel and their bilinear weights: the full-res
// pixel centre sits a quarter of a quarter-res pixel before (even) or after (odd) the centre
// of quarter-res pixel p / 2.
BilinearTaps layeredTaps(ivec2 p) {
  vec2 offset = vec2((p.x & 1) != 0 ? 0.25f : -0.25f, (p.y & 1) != 0 ? 0.25f : -0.25f);
  return bilinearTaps(p / 2, offset, halfSize());
}

vec4 layeredUpsampleNear(ivec2 p) {
  BilinearTaps t = layeredTaps(p);
  return bilinearBlend(nearTexel(t.lo), nearTexel(ivec2(t.hi.x, t.lo.y)),
                       nearTexel(ivec2(t.lo.x, t.hi.y)), nearTexel(t.hi), t.f);
}

// The far layer, bilinear but weighed by how alike each texel's CoC is to the pixel's, so a
// sharp subject's texels do not blend into the blurred wall beside it, nor the wall's into it.
float layeredLikeness(float texelCoc, float coc) {
  return max(1.0f - abs(texelCoc - coc) / (1.0f + 0.5f * abs(coc)), 1e-3f);
}

vec4 layeredFarTap(ivec2 q, float bilinear, float coc) {
  return bilinear * layeredLikeness(halfCoc(q), coc) * vec4(farTexel(q), 1.0f);
}

vec3 layeredUpsampleFar(ivec2 p, float coc) {
  BilinearTaps t = layeredTaps(p);
  vec4 sum = layeredFarTap(t.lo, (1.0f - t.f.x) * (1.0f - t.f.y), coc) +
             layeredFarTap(ivec2(t.hi.x, t.lo.y), t.f.x * (1.0f - t.f.y), coc) +
             layeredFarTap(ivec2(t.lo.x, t.hi.y), (1.0f - t.f.x) * t.f.y, coc) +
             layeredFarTap(t.hi, t.f.x * t.f.y, coc);
  return vec3(sum) / sum.w;
}

// The full-res gather of slight blur, texel by texel over the square of every pixel that can
// reach this one (as far as the reach, at most the largest slight radius, plus half a pixel):
// exact, and the same whatever the tile's reach beyond that, since the texels it adds do not
// reach. Near samples blurred enough for the near layer are left to it.
vec3 layeredSlightPixel(ivec2 p, float centreCoc, float reach) {
  ivec2 size = fullSize();
  int dense = int(floor(min(reach, kLayeredSlightMaxRadius) + 0.5f));
  vec4 sum = vec4(0.0f);
  float others = 0.0f;  // the weight of every sample but the pixel itself
  for (int dy = -dense; dy <= dense; ++dy)
    for (int dx = -dense; dx <= dense; ++dx) {
      ivec2 q = p + ivec2(dx, dy);
      if (q.x < 0 || q.y < 0 || q.x >= size.x || q.y >= size.y) continue;
      float c = fullCoc(q);
      if (c <= -kLayeredNearMinCoc) continue;  // the near layer's
      float d = sqrt(float(dx * dx + dy * dy));
      float w =
          layeredSampleWeight(layeredReachRadius(c, centreCoc, 0.5f), d, 1.0f, 1.0f, 3.14159265f);
      sum += w * vec4(sanitizeColor3(sharpColor(q)), 1.0f);
      if (dx != 0 || dy != 0) others += w;
    }
  // Nothing else reaches the pixel: itself, exactly (w c / w need not round back to c).
  return others > 0.0f ? vec3(sum) / sum.w : sanitizeColor3(sharpColor(p));
}

// What lies behind a pixel of the near layer, which hides it in the sharp frame: on each of the
// four axes, the first pixel within kLayeredFillReach that is not near itself, weighing 1 / k^2
// at k pixels; its sharp colour as far as it is in focus (the slight-blur range) and the far
// layer as far as it is blurred. The far layer, with a small weight of its own, fills in where
// no such pixel is close. A thin near wire then shows the wall behind it as the wall beside it
// (the lens sees around the wire), not the quarter-res hole fill, which smeared the wall along
// the wire.
vec3 layeredBehindNearPixel(ivec2 p, vec3 far) {
  ivec2 size = fullSize();
  vec3 sharpSum = vec3(0.0f);
  float farWeight = kLayeredFillFarWeight;
  float sum = kLayeredFillFarWeight;
  for (int axis = 0; axis < 4; ++axis)
    for (int k = 1; k <= kLayeredFillReach; ++k) {
      ivec2 q = p + k * layeredFillStep(axis);
      if (q.x < 0 || q.y < 0 || q.x >= size.x || q.y >= size.y) break;
      float c = fullCoc(q);
      if (c <= -kLayeredNearMinCoc) continue;
      float w = 1.0f / float(k * k);
      float t = layeredFarShare(c);
      sharpSum += (w * (1.0f - t)) * sanitizeColor3(sharpColor(q));
      farWeight += w * t;
      sum += w;
      break;
    }
  return (sharpSum + farWeight * far) / sum;
}

vec3 layeredCompositePixel(ivec2 p) {
  // Sanitised as the shared composite does: a bad pixel must not stay NaN in a copied tile.
  vec3 sharp = sanitizeColor3(sharpColor(p));
  float reach = pixelReach(p);
  if (reach < 0.5f) return sharp;  // an in-focus tile: a copy
  float c = fullCoc(p);
  float t = layeredFarShare(c);
  vec3 base;
  if (c <= -kLayeredNearMinCoc) {  // the near layer's own pixel: what it hides
    base = layeredBehindNearPixel(p, layeredUpsampleFar(p, c));
  } else {
    base = t < 1.0f ? layeredSlightPixel(p, c, reach) : vec3(0.0f);
    if (t > 0.0f) base = mix(base, layeredUpsampleFar(p, c), t);
  }
  vec4 nearLayer = layeredUpsampleNear(p);
  return vec3(nearLayer) + (1.0f - nearLayer.w) * base;
}

// ---- highlights: bright quarter-res texels drawn as whole discs of the aperture's shape.
// The gather samples a large disc at a few hundred points, so a lone bright texel reaches only
// the pixels whose samples land on it: its disc breaks into a pattern of rings and loses its
// energy. A texel far brighter than its neighbours therefore gives up its excess light, which
// is splatted over its whole disc instead (scatter as gather over the highlights near each
// pixel), each pixel weighed by its disc's cover over the disc's total cover, so the disc
// keeps the texel's energy (exactly on its texel's lattice, within 0.6 % at an offset within
// it: layeredHighlightTotal), with a flat plateau and an edge one texel wide. It is
// occluded as the gather occludes: a highlight behind a pixel reaches it no farther than the
// pixel's own CoC, so a far light is cut by a sharp subject; where the near layer covers a
// pixel, a far light shows as much as the near layer leaves its ray open
// (layered_occlusion.glsl).

// A texel is a highlight when its luminance is above kLayeredHighlightMin and this many times
// the median of the texels kLayeredHighlightRing away (the square ring around them: a light up
// to 5 texels wide, or one straddling texels as a moving one does, is a highlight in each of
// its texels). The median, not the mean: the ring of a texel at a light's edge runs through
// the light, whose texels would raise a mean to near the texel's own level and leave most of
// its light to the gather, whose sparse samples break it into rings and speckle. The texel
// keeps that level and gives up the rest, so a light that crosses the threshold gives up
// nothing yet (no popping).
const float kLayeredHighlightRatio = 4.0f;
const int kLayeredHighlightRing = 3;
const float kLayeredHighlightMin = 1.0f;
// Discs of this radius (quarter-res px) and more keep the total of their texel's own lattice
// (layeredHighlightTotal).
const float kLayeredOffsetTotalRadius = 4.0f;

float layeredLuminance(vec3 c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

// One texel's excess light (rgb; zero when it is no highlight). Only blurred texels (the near
// layer's CoC or more), whose discs the quarter-res gather draws, have any.
// Expects halfSize(), halfTexel(ivec2) (rgb, w CoC).
vec3 layeredHighlightExcess(ivec2 p) {
  vec4 c = halfTexel(p);
  if (abs(c.w) < kLayeredNearMinCoc) return vec3(0.0f);
  float l = layeredLuminance(vec3(c));
  if (!(l > kLayeredHighlightMin)) return vec3(0.0f);
  ivec2 size = halfSize();
  float ring[24];  // 8 kLayeredHighlightRing texels (a literal: the C++ twin needs one)
  int n = 0;
  int darker = 0;  // ring texels below the level at which this texel stops being a highlight
  float quarter = l / kLayeredHighlightRatio;
  for (int dy = -kLayeredHighlightRing; dy <= kLayeredHighlightRing; ++dy)
    for (int dx = -kLayeredHighlightRing; dx <= kLayeredHighlightRing; ++dx) {
      ivec2 q = p + ivec2(dx, dy);
      if ((abs(dx) < kLayeredHighlightRing && abs(dy) < kLayeredHighlightRing) || q.x < 0 ||
          q.y < 0 || q.x >= size.x || q.y >= size.y)
        continue;
      ring[n] = layeredLuminance(vec3(halfTexel(q)));
      if (ring[n] < quarter) darker += 1;
      n += 1;
    }
  // Fewer than half the ring darker: the median is at least that level and the texel no
  // highlight, decided without sorting (the common case). Else the exact median.
  if (n == 0 || 2 * darker < n) return vec3(0.0f);
  for (int i = 1; i < n; ++i) {  // insertion sort
    float v = ring[i];
    int j = i;
    while (j > 0 && ring[j - 1] > v) {
      ring[j] = ring[j - 1];
      j -= 1;
    }
    ring[j] = v;
  }
  float median = (n & 1) != 0 ? ring[n / 2] : 0.5f * (ring[n / 2 - 1] + ring[n / 2]);
  float level = kLayeredHighlightRatio * median;
  if (l <= level) return vec3(0.0f);
  return vec3(c) * (1.0f - level / l);
}

// How much of pixel p a highlight's disc covers: 1 inside, a ramp one texel wide at its edge.
// d = the highlight's place - p; radius its reach radius (quarter-res px); turned as the
// gather's apertureDistance takes it.
float layeredSplatCover(vec2 d, float radius, bool turned, vec2 clip) {
  return clamp(radius - apertureDistance(d, turned, clip) + 0.5f, 0.0f, 1.0f);
}

// The total cover of the disc of the highlight at texel `at` (its place offset within it),
// unoccluded: the sum its pixels' weights are divided by. Where the disc lies on the lattice
// changes the total of a disc a texel in radius by up to 6 %, so small discs sum at their
// offset; from kLayeredOffsetTotalRadius on it changes it by under 0.6 %, and the disc keeps
// the total at its texel's centre (which the CPU takes from its sorted aperture distances).
float layeredHighlightTotal(ivec2 at, float coc, vec2 offset) {
  float radius = abs(coc) * 0.25f;
  if (radius >= kLayeredOffsetTotalRadius) offset = vec2(0.0f);
  bool turned = u_lensInversion != 0 && coc < 0.0f;
  vec2 clip = layeredCatEye(at);
  int extent = int(ceil(radius + 1.0f));  // half a texel of ramp, half of offset
  float total = 0.0f;
  for (int dy = -extent; dy <= extent; ++dy)
    for (int dx = -extent; dx <= extent; ++dx)
      total += layeredSplatCover(vec2(float(dx), float(dy)) + offset, radius, turned, clip);
  return total;
}

// A highlight's weight at pixel p (CoC centreCoc): its disc's cover, occluded as the gather's
// samples are (layeredReachRadius), over its total; times the share of its block it stands for.
// A far highlight at a near pixel is not clamped: what the near layer hides of it is
// layeredHighlightVisibility's (layered_occlusion.glsl).
float layeredSplatWeight(ivec2 p, float centreCoc, ivec2 at, vec2 offset, float coc, float share,
                         float total) {
  bool pastNear = centreCoc <= -kLayeredNearMinCoc && coc > -kLayeredNearMinCoc;
  float radius = pastNear ? abs(coc) * 0.25f : layeredReachRadius(coc, centreCoc, 0.25f);
  bool turned = u_lensInversion != 0 && coc < 0.0f;
  return share * layeredSplatCover(vec2(at - p) + offset, radius, turned, layeredCatEye(at)) /
         total;
}

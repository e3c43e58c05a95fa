// The layered method's per-pixel math: tiles of the CoC, a near layer with coverage and a far
// layer without halos gathered at quarter resolution, composited over the sharp frame with a
// full-resolution gather where the blur is slight.
//
// Every sample is treated as the disc it scatters (scatter as you gather): a sample at
// distance d reaches the pixel when its own CoC radius r exceeds d, with a one-pixel ramp,
// and then weighs its disc's density, the sampled area over the disc's area (pi r^2 for a
// round aperture). The quarter-res discs take the aperture's shape (aperture.glsl); the slight
// blur's, a few pixels wide, stay round. A near layer summing
// those weights is its coverage: a blurred foreground that covers the whole disc is opaque, a
// bar thinner than its disc lets what is behind it show through, and its edge is as wide as
// its CoC. A sample behind the pixel cannot spread over it (the pixel occludes it), so its
// radius is clamped to the pixel's own. Sharp pixels reach only themselves, so a sharp
// subject never bleeds into the blurred background behind it; where the foreground hides the
// background, the far layer falls back to the plain mean of the background samples around.

// Full-res pixels per tile side (8 quarter-res pixels).
const int kLayeredTile = 16;
// CoC diameters (full-res px): samples blurred at least this much to the near side make the
// quarter-res near layer; slighter blur is gathered at full resolution, where the composite
// moves from the full-res gather to the quarter-res far layer between these two.
const float kLayeredNearMinCoc = 4.0f;
const float kLayeredSlightFrom = 4.0f;
const float kLayeredSlightTo = 6.0f;
// The full-res gather's largest radius (full-res px).
const float kLayeredSlightMaxRadius = 3.0f;
// Under a pixel of the near layer, how far (full-res px) the composite looks along each axis
// for a pixel that is not near, and the far layer's own weight there (layeredBehindNearPixel).
const int kLayeredFillReach = 4;
const float kLayeredFillFarWeight = 0.05f;

// How much a full-res pixel of CoC c takes the far layer rather than the full-res gather of
// slight blur: 0 up to kLayeredSlightFrom, 1 from kLayeredSlightTo, linear between.
float layeredFarShare(float c) {
  return clamp((abs(c) - kLayeredSlightFrom) / (kLayeredSlightTo - kLayeredSlightFrom), 0.0f, 1.0f);
}

// The composite's four axes, left, right, up, down.
ivec2 layeredFillStep(int axis) {
  return axis == 0 ? ivec2(-1, 0) : axis == 1 ? ivec2(1, 0) : axis == 2 ? ivec2(0, -1) : ivec2(0, 1);
}

// A sample's radius as seen from a pixel with CoC centreCoc: its own, but no larger than the
// pixel's when the sample lies behind it (a larger signed CoC is farther).
float layeredReachRadius(float sampleCoc, float centreCoc, float scale) {
  float r = abs(sampleCoc) * scale;
  return sampleCoc > centreCoc ? min(r, abs(centreCoc) * scale) : r;
}

// A sample's weight: its disc's density over `area`, the area the sample stands for, times how
// much of that area its disc covers at distance d (in the disc's own shape, apertureDistance):
// a ramp as wide as the samples' spacing (at least a pixel), centred on the disc's edge.
// unitArea is the area of the disc's shape at radius 1 (pi for a circle). The ramp multiplies
// by its width's reciprocal: one division a sample fewer in the SIMD rows, which hoist it.
float layeredSampleWeight(float radius, float d, float area, float spacing, float unitArea) {
  float cover = clamp((radius - d) * (1.0f / max(spacing, 1.0f)) + 0.5f, 0.0f, 1.0f);
  float r = max(radius, 0.5f);
  return cover * area / (unitArea * r * r);
}

// A hole's fill (a pixel no background sample reaches, hidden by the foreground): the
// background samples around it, the nearest weighing most, at distance d in samples' spacings
// 1 / (1 + t^4), so the fill follows the background beside the hole rather than a plain mean
// of the whole sampled disc, where one far, bright sample (a lamp's rim) made speckle.
float layeredHoleWeight(vec2 offset, float spacing) {
  float t2 = dot(offset, offset) / (spacing * spacing);
  return 1.0f / (1.0f + t2 * t2);
}

// The gathers' rings: the centre, then ring k of 8k points at k spacings. Each point stands
// for the same area, a quarter of pi spacing^2: the rings' annuli tile a disc half a spacing
// wider than the outer ring, so a disc that covers the sampled disc weighs 1.
float layeredSampleArea(float spacing) {
  return 0.25f * 3.14159265f * spacing * spacing;
}

// The downsample's output: the block's foreground (rgb, w CoC) and the share it covers.
struct LayeredTexel {
  vec4 colorCoc;
  float share;
};

// The gather's outputs: the two layers, and the near layer's CoC (its samples' mean, weighed as
// they cover the pixel; 0 where it has none), the splat's first guess at what occludes a far
// highlight there (layered_occlusion.glsl).
struct LayeredLayers {
  vec4 nearLayer;
  vec4 farLayer;
  float nearCoc;
};

// The chain-floor model (chain_floor.h). Every count is of fused multiply-adds a method cannot
// do without, per frame, whatever the content: the interpolation between texels, the tap
// planning, clamps, compares and square roots are left out, so the FMA term of the floor is
// a lower bound and not a profile.
#include "chain_floor.h"

namespace bench {
namespace {

using postfx::MethodInfo;
using postfx::MethodParams;

double param(const MethodInfo& m, const MethodParams& p, const char* name) {
  return postfx::param_value(m, p, name);
}

// Gaussian, one pass (blur) of two halves, x and y: in each, every quarter-res pixel takes
// `taps` taps of a weight table over 3 channels, one FMA per tap and channel.
double gaussian_pass(const MethodInfo& m, const MethodParams& p, int w, int h,
                     std::string_view pass) {
  if (pass != "blur") return 0;
  return 2 * quarter_pixels(w, h) * param(m, p, "taps") * 3;
}

// Circular, one pass (blur) of two halves, x and y, each: 2 radius + 1 taps per quarter-res
// pixel, 3 channels, and per component 2 FMAs a tap: the x half multiplies a real colour by a
// complex weight (re and im), the y half needs only the real part of the weighted sum,
// Re(u z) = u_re z_re - u_im z_im, with the components' A and B folded into u (kernels.cpp,
// circularYWeights).
double circular_pass(const MethodInfo& m, const MethodParams& p, int w, int h,
                     std::string_view pass) {
  if (pass != "blur") return 0;
  const double taps = 2 * param(m, p, "radius") + 1;
  return 2 * quarter_pixels(w, h) * taps * 3 * 2 * param(m, p, "components");
}

// Poisson, one pass (gather): `points` samples per quarter-res pixel, each added into 3
// channels and the weight sum (3 + 1 FMAs); with halo-fix the depth-aware weight adds 3 (the
// sample's CoC scaled to a radius, the reach ramp, the mix between 1 and the radius).
double poisson_pass(const MethodInfo& m, const MethodParams& p, int w, int h,
                    std::string_view pass) {
  if (pass != "gather") return 0;
  const double per_sample = 4 + (param(m, p, "halo-fix") != 0 ? 3 : 0);
  return quarter_pixels(w, h) * param(m, p, "points") * per_sample;
}

// Layered, the gather: every quarter-res pixel takes up to 1 + 4 rings (rings + 1) samples
// (the centre and ring k of 8k points); per sample 2 FMAs for the squared distance, 5 for the
// weight (the sample's reach radius, the cover ramp, the radius squared, share x cover, x the
// area over the disc's), and 3 + 1 accumulating colour and weight into the near or the far
// layer: 11. Counted for every pixel, as the convolutions are (in-focus tiles skip it, so on
// a frame with much in focus this overstates the floor).
double layered_pass(const MethodInfo& m, const MethodParams& p, int w, int h,
                    std::string_view pass) {
  if (pass != "gather") return 0;
  const double rings = param(m, p, "rings");
  return quarter_pixels(w, h) * (1 + 4 * rings * (rings + 1)) * 11;
}

}  // namespace

double quarter_pixels(int w, int h) {
  return static_cast<double>((w + 1) / 2) * static_cast<double>((h + 1) / 2);
}

bool floor_modelled(const MethodInfo& m) {
  return m.name == "gaussian" || m.name == "circular" || m.name == "poisson" || m.name == "layered";
}

double pass_fmas(const MethodInfo& m, const MethodParams& p, int w, int h, std::string_view pass) {
  if (m.name == "gaussian") return gaussian_pass(m, p, w, h, pass);
  if (m.name == "circular") return circular_pass(m, p, w, h, pass);
  if (m.name == "poisson") return poisson_pass(m, p, w, h, pass);
  if (m.name == "layered") return layered_pass(m, p, w, h, pass);
  return 0;
}

// Per full-res pixel. The shared composite: a bilinear blend of the quarter-res result (3
// lerps x 3 channels) and the mix with the sharp pixel (3): 12. The layered composite: the
// near layer bilinear (3 lerps x 4 channels), the far layer's 4 CoC-weighted taps (4 x (3 + 1))
// and the near layer over the result (3): 31; its full-res gather of slight blur is left out.
// The CoC and the downsample (a few operations a full-res pixel) count none: their cost is
// their bytes.
double composite_fmas(const MethodInfo& m, int w, int h) {
  const double pixels = static_cast<double>(w) * h;
  if (m.name == "layered") return pixels * 31;
  return floor_modelled(m) ? pixels * 12 : 0;
}

double chain_fmas(const MethodInfo& m, const MethodParams& p, int w, int h,
                  const std::vector<std::string>& passes) {
  double fmas = composite_fmas(m, w, h);
  for (const std::string& pass : passes) fmas += pass_fmas(m, p, w, h, pass);
  return fmas;
}

// 3 float32 colour planes and the depth read, 3 colour planes written: 28 bytes a full-res
// pixel. No quarter-res intermediate is counted: a chain that ran its passes over rolling bands
// of rows would keep them in cache, so none of them must reach memory. Counted the STREAM way
// (no write-allocate traffic), as the triad bandwidth it is divided by.
double chain_bytes(int w, int h) {
  return static_cast<double>(w) * h * (3 + 1 + 3) * sizeof(float);
}

double floor_seconds(double fmas, double bytes, double peak_gflops, double triad_gbs) {
  if (peak_gflops <= 0 || triad_gbs <= 0) return 0;
  return 2 * fmas / (peak_gflops * 1e9) + bytes / (triad_gbs * 1e9);
}

}  // namespace bench

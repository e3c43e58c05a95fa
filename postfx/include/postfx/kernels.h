// Kernel construction shared by every path: circular complex weights, Gaussian weights,
// Poisson-disc points. Generated once on the CPU; no coefficient is typed in twice.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "base/export.h"

namespace postfx {

struct CircularComponentCoeffs {
  float a, b, A, B;  // decay, phase, weight of real part, weight of imaginary part
};

// The published sets (postfx/data/circular_kernels.csv, compiled in), components 1..6.
BOKEH_API const std::vector<CircularComponentCoeffs>& circular_coefficients(int components);

struct CircularKernel {
  int components = 0;
  int radius = 0;  // taps either side: taps at x = i / radius, i = -radius..radius
  std::vector<CircularComponentCoeffs> coeffs;
  // Per component, 2 * radius + 1 complex 1-D weights after Garcia's normalisation.
  std::vector<std::vector<std::complex<float>>> weights;
  // Per component, Niemitalo's real y-pass weights (for g_r, for g_i) per tap.
  std::vector<std::vector<float>> y_weight_re, y_weight_im;
  double normalisation = 0;  // the S of Garcia's 1/sqrt(S), before scaling
};

BOKEH_API CircularKernel make_circular_kernel(int components, int radius);

// The discrete 2-D kernel the two passes apply, (2r+1)^2 values, row-major.
BOKEH_API std::vector<double> circular_kernel_2d(const CircularKernel& k);

struct KernelQuality {
  double ripple = 0;      // std / mean of the continuous kernel inside r < 0.8
  double disc_error = 0;  // sum |K/mean - disc| / sum disc over the grid (disc: r <= 1)
};
// Measured on a 401 x 401 grid over [-1, 1]^2, the way the data file's header states.
BOKEH_API KernelQuality measure_circular_quality(int components);

// Normalised 1-D Gaussian weights at offsets t = i / ((taps - 1) / 2).
BOKEH_API std::vector<float> gaussian_weights(int taps, float sigma);

struct Point2 {
  float x, y;
};
// `count` points in the unit disc, deterministic, no two closer than the returned
// min_distance (dart throwing with a shrinking minimum distance).
struct PoissonDisc {
  std::vector<Point2> points;
  float min_distance = 0;
};
BOKEH_API PoissonDisc make_poisson_disc(int count);

}  // namespace postfx

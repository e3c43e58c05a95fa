// dof kernel: the circular kernel the blur uses, as CSV sections on stdout.
#include <cstdio>
#include <numeric>
#include <string>

#include "args.h"
#include "commands.h"
#include "postfx/dof.h"
#include "postfx/kernels.h"

namespace dofcli {

int run_kernel(std::span<const std::string> argv) {
  // The kernel is the circular method's: its defaults and checks are the registry's.
  const postfx::MethodInfo& circular = *postfx::find_method("circular");
  const auto fallback = [&](const char* name) {
    return format_number(postfx::param_value(circular, {}, name));
  };
  Args args(std::vector<Flag>{
      {"components", "N", fallback("components"), "kernel components, 1..6"},
      {"radius", "N", fallback("radius"),
       "taps either side of the centre, 1..64 (2N+1 taps per pass)"},
  });
  args.parse(argv);
  if (args.help_requested()) {
    std::fputs(
        args.help(
                "dof kernel [--components N] [--radius N]",
                "Prints the circular separable kernel as CSV in three sections, each opened by\n"
                "a line '# section: NAME' and then its own header row:\n"
                "  taps:       component,tap,x,re,im,y_re,y_im  (x = tap / radius, -1..1; re, im:\n"
                "              normalised 1-D complex weight; y_re, y_im: Niemitalo's real y-pass\n"
                "              weights for the real and imaginary x-pass results)\n"
                "  components: component,a,b,A,B  (decay, phase, weight of Re, weight of Im)\n"
                "  summary:    key,value  (components, radius, taps, normalisation S, sum_2d:\n"
                "              sum of the discrete 2-D kernel (1 when normalised), ripple and\n"
                "              disc_error of the continuous kernel on a 401x401 grid)\n"
                "Components are numbered from 0.")
            .c_str(),
        stdout);
    return 0;
  }
  postfx::DofSettings s;
  s.method = circular.name;
  const int components = args.integer("components"), radius = args.integer("radius");
  s.params = {{"components", components}, {"radius", radius}};
  if (std::string err = postfx::validate(s); !err.empty()) throw UsageError(err);

  const postfx::CircularKernel k = postfx::make_circular_kernel(components, radius);
  const std::vector<double> k2 = postfx::circular_kernel_2d(k);
  const double sum_2d = std::accumulate(k2.begin(), k2.end(), 0.0);
  const postfx::KernelQuality q = postfx::measure_circular_quality(components);

  std::printf("# section: taps\ncomponent,tap,x,re,im,y_re,y_im\n");
  for (int c = 0; c < k.components; ++c)
    for (int i = -k.radius; i <= k.radius; ++i) {
      const int t = i + k.radius;
      std::printf(
          "%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g\n", c, i, static_cast<double>(i) / k.radius,
          static_cast<double>(k.weights[c][t].real()), static_cast<double>(k.weights[c][t].imag()),
          static_cast<double>(k.y_weight_re[c][t]), static_cast<double>(k.y_weight_im[c][t]));
    }
  std::printf("# section: components\ncomponent,a,b,A,B\n");
  for (int c = 0; c < k.components; ++c) {
    const postfx::CircularComponentCoeffs& co = k.coeffs[c];
    std::printf("%d,%.9g,%.9g,%.9g,%.9g\n", c, static_cast<double>(co.a), static_cast<double>(co.b),
                static_cast<double>(co.A), static_cast<double>(co.B));
  }
  std::printf("# section: summary\nkey,value\n");
  std::printf("components,%d\nradius,%d\ntaps,%d\n", k.components, k.radius, 2 * k.radius + 1);
  std::printf("normalisation,%.12g\nsum_2d,%.12g\nripple,%.9g\ndisc_error,%.9g\n", k.normalisation,
              sum_2d, q.ripple, q.disc_error);
  return 0;
}

}  // namespace dofcli

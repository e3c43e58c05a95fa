#include "pass_tables.h"

#include <cmath>

#include "postfx/kernels.h"

namespace postfx {

PassTables make_pass_tables(const DofSettings& s) {
  PassTables t;
  switch (s.method) {
    case Method::Poisson:
      for (const Point2& p : make_poisson_disc(s.poisson_points).points) {
        t.poisson_x.push_back(p.x);
        t.poisson_y.push_back(p.y);
        t.poisson_length.push_back(std::hypot(p.x, p.y));
      }
      break;
    case Method::Gaussian: {
      const int half = (s.gaussian_taps - 1) / 2;
      for (int i = -half; i <= half; ++i) t.gauss_offsets.push_back(static_cast<float>(i) / half);
      t.gauss_weights = gaussian_weights(s.gaussian_taps, s.gaussian_sigma);
      break;
    }
    case Method::Circular: {
      const int r = s.circular_radius;
      const CircularKernel k = make_circular_kernel(s.circular_components, r);
      t.circ_components = s.circular_components;
      for (int i = -r; i <= r; ++i) t.circ_offsets.push_back(static_cast<float>(i) / r);
      t.circ_x_re.resize(k.components);
      t.circ_x_im.resize(k.components);
      for (int c = 0; c < k.components; ++c)
        for (auto w : k.weights[c]) {
          t.circ_x_re[c].push_back(w.real());
          t.circ_x_im[c].push_back(w.imag());
        }
      t.circ_y_re = k.y_weight_re;
      t.circ_y_im = k.y_weight_im;
      break;
    }
  }
  return t;
}

CocParams make_coc_params(const CocSettings& c, int image_width) {
  return {c.model, thin_lens_scale_px(c.lens, image_width), c.lens.focus_m, c.focal_range_m,
          c.max_coc_px};
}

}  // namespace postfx

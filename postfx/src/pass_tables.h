// The tables each method's passes read (Poisson points, Gaussian and circular taps and
// weights), built once on the CPU from kernels.h for any path that needs them as plain
// arrays: the GL path uploads exactly these, so no number is typed in twice.
#pragma once

#include <vector>

#include "passes.h"
#include "postfx/dof.h"

namespace postfx {

struct PassTables {
  std::vector<float> poisson_x, poisson_y, poisson_length;
  std::vector<float> gauss_offsets, gauss_weights;  // normalised offsets, -1..1
  int circ_components = 0;
  std::vector<float> circ_offsets;  // normalised offsets, -1..1
  // Per component, per tap: the x pass's complex weight and the y pass's two real weights.
  std::vector<std::vector<float>> circ_x_re, circ_x_im, circ_y_re, circ_y_im;
};

// Only the chosen method's tables are filled.
PassTables make_pass_tables(const DofSettings& settings);

// The CoC pass's parameters for a frame this wide.
CocParams make_coc_params(const CocSettings& coc, int image_width);

}  // namespace postfx

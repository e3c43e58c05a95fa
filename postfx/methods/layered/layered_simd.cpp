// The layered method's SIMD rows. The gather and the composite read at per-pixel radii with
// point samples and branch per sample on its layer, which Highway would do with gathers and
// masks; for now every target runs the reference rows (the passes' cost is measured in
// postfx_bench), so each target's table is the reference's.
#include "methods/layered/layered.h"

namespace postfx {

const LayeredKernels* layered_simd_kernels(std::int64_t) {
  return &layered_reference_kernels();
}

}  // namespace postfx

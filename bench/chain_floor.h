// The floor of a depth-of-field chain: a model of the arithmetic a method must do per frame
// (its useful FMAs) and of the memory traffic no chain can avoid (its compulsory bytes), so
// postfx_bench can set a chain's time against the time those would take at the peak FMA rate
// and the triad bandwidth it measured. The one home of the FMA counts: postfx_bench's GFLOP/s
// counters use them too.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "postfx/methods.h"

namespace bench {

// Quarter-res pixels of a w x h frame (half the width and half the height, rounded up).
double quarter_pixels(int w, int h);

// Whether the model below knows this method (else every count is 0 and no floor is shown).
bool floor_modelled(const postfx::MethodInfo& m);

// Useful FMAs of one of the method's own blur or gather passes, by its pass name; 0 for the
// shared passes and for passes the model leaves out (tiles, bins, highlight lists).
double pass_fmas(const postfx::MethodInfo& m, const postfx::MethodParams& p, int w, int h,
                 std::string_view pass);

// Useful FMAs of the composite: the shared one, or the method's own where it composites itself.
double composite_fmas(const postfx::MethodInfo& m, int w, int h);

// The whole chain: pass_fmas over `passes` (DepthOfField::pass_names()) plus the composite.
double chain_fmas(const postfx::MethodInfo& m, const postfx::MethodParams& p, int w, int h,
                  const std::vector<std::string>& passes);

// Compulsory bytes of any chain on a w x h frame: colour (3 float32 planes) and depth in,
// colour (3 planes) out, each once.
double chain_bytes(int w, int h);

// Seconds the floor takes: fmas at peak_gflops (2 flops an FMA) plus bytes at triad_gbs.
double floor_seconds(double fmas, double bytes, double peak_gflops, double triad_gbs);

}  // namespace bench

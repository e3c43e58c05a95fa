// The chain-floor model of bench/chain_floor.cpp (postfx_bench's floor_ratio) against counts
// done by hand from its stated derivations, on the registry's own presets.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "chain_floor.h"
#include "postfx/dof.h"
#include "postfx/methods.h"

namespace {

struct Preset {
  const postfx::MethodInfo* method;
  postfx::MethodParams params;
  std::vector<std::string> passes;
};

Preset preset(const char* method, const char* name) {
  const postfx::MethodInfo* m = postfx::find_method(method);
  EXPECT_NE(m, nullptr) << method;
  const postfx::Preset* p = postfx::find_preset(*m, name);
  EXPECT_NE(p, nullptr) << name;
  postfx::DofSettings s;
  s.method = method;
  s.params = p->values;
  s.target = postfx::Target::Scalar;
  return {m, p->values, postfx::DepthOfField(s).pass_names()};
}

}  // namespace

// circular2 (radius 8) at 1920x1080: 960 x 540 quarter-res pixels x 17 taps x 3 channels x
// 2 components x 2 FMAs, in each of the blur's two halves, then 12 FMAs a full-res pixel to
// composite.
TEST(ChainFloor, Circular2At1080pMatchesHandCount) {
  const Preset c = preset("circular", "circular2");
  const double per_pass = 960.0 * 540 * 17 * 3 * 2 * 2;
  EXPECT_DOUBLE_EQ(bench::pass_fmas(*c.method, c.params, 1920, 1080, "blur"), 2 * per_pass);
  EXPECT_DOUBLE_EQ(bench::pass_fmas(*c.method, c.params, 1920, 1080, "coc"), 0.0);
  EXPECT_DOUBLE_EQ(bench::chain_fmas(*c.method, c.params, 1920, 1080, c.passes),
                   2 * per_pass + 1920.0 * 1080 * 12);
  EXPECT_DOUBLE_EQ(bench::chain_bytes(1920, 1080), 1920.0 * 1080 * 28);
}

// Odd sizes round the quarter-res frame up; gaussian13 takes 13 taps x 3 channels a half.
TEST(ChainFloor, Gaussian13AtOddSizeRoundsQuarterResUp) {
  const Preset g = preset("gaussian", "gaussian13");
  EXPECT_DOUBLE_EQ(bench::quarter_pixels(1281, 721), 641.0 * 361);
  EXPECT_DOUBLE_EQ(bench::chain_fmas(*g.method, g.params, 1281, 721, g.passes),
                   2 * 641.0 * 361 * 13 * 3 + 1281.0 * 721 * 12);
}

// poisson32: 32 points x (3 + 1 accumulations + 3 for the depth-aware weight); without
// halo-fix the weight is 1 and costs none. layered4: 1 + 4 x 4 x 5 = 81 samples x 11 FMAs and
// its own composite of 31 a full-res pixel instead of the shared 12.
TEST(ChainFloor, GathersMatchHandCount) {
  const Preset p = preset("poisson", "poisson32");
  const Preset q = preset("poisson", "poisson32-no-halo-fix");
  EXPECT_DOUBLE_EQ(bench::pass_fmas(*p.method, p.params, 640, 360, "gather"), 320.0 * 180 * 32 * 7);
  EXPECT_DOUBLE_EQ(bench::pass_fmas(*q.method, q.params, 640, 360, "gather"), 320.0 * 180 * 32 * 4);
  const Preset l = preset("layered", "layered4");
  EXPECT_DOUBLE_EQ(bench::chain_fmas(*l.method, l.params, 640, 360, l.passes),
                   320.0 * 180 * 81 * 11 + 640.0 * 360 * 31);
}

// 1e9 FMAs at 100 GFLOP/s (2 flops each) take 20 ms; 1e9 bytes at 50 GB/s another 20 ms.
TEST(ChainFloor, FloorAddsTheTwoTerms) {
  EXPECT_DOUBLE_EQ(bench::floor_seconds(1e9, 1e9, 100, 50), 0.04);
  EXPECT_DOUBLE_EQ(bench::floor_seconds(1e9, 1e9, 0, 50), 0.0);  // a rate not measured: none
}

// What sanitising non-finite colour costs (issue 14). The shared downsample sanitises every
// colour value it reads (postfx's SanitizeColor: NaN to 0, held to +-65504), fused into its
// loads, so there is no pass to switch off. Measured here in one process, at the best
// Highway target on one thread, 1920x1080:
//   sanitize/copy      the three full-res colour planes loaded and stored: the memory traffic
//                      a pass of its own would have
//   sanitize/sanitize  the same with SanitizeColor between load and store: a sanitise pass
//                      of its own (the upper bound of what sanitising could cost)
//   pass/downsample    the shared downsample that carries the fused sanitising
//   chain/<default>    the default method's whole chain
// and at the end the ratios of their CPU times: the separate pass against the chain, and its
// arithmetic alone (sanitize minus copy: all the fused version adds, the loads being the
// downsample's own) against the downsample and the chain.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sanitize_bench.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "simd/common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace bench {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// n floats from `in` to `out`, through SanitizeColor when `sanitize`; n a multiple of the
// vector (the caller's planes are).
void Stream(const float* in, float* out, long n, bool sanitize) {
  const hn::ScalableTag<float> d;
  const long lanes = static_cast<long>(hn::Lanes(d));
  if (sanitize)
    for (long i = 0; i < n; i += lanes)
      hn::StoreU(postfx::HWY_NAMESPACE::SanitizeColor(hn::LoadU(d, in + i)), d, out + i);
  else
    for (long i = 0; i < n; i += lanes) hn::StoreU(hn::LoadU(d, in + i), d, out + i);
}

}  // namespace HWY_NAMESPACE
}  // namespace bench
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "postfx/dof.h"
#include "postfx/methods.h"

namespace bench {
HWY_EXPORT(Stream);

namespace {

constexpr int kW = 1920, kH = 1080;

struct Frame {
  postfx::RgbImage color{kW, kH}, out{kW, kH}, copy{kW, kH};
  postfx::Plane depth{kW, kH};
  Frame() {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        for (auto& p : color.c) p.at(x, y) = 4.0f * u(rng);
        depth.at(x, y) = 0.5f + 30.0f * u(rng);
      }
  }
};

Frame& frame() {
  static Frame f;
  return f;
}

postfx::DofSettings settings() {
  postfx::DofSettings s;
  s.coc.lens = {50.0f, 1.4f, 5.0f, 36.0f};
  s.threads = 1;
  return s;
}

void bm_stream(benchmark::State& st, bool sanitize) {
  Frame& f = frame();
  for (auto _ : st) {
    for (int ch = 0; ch < 3; ++ch)
      for (int y = 0; y < kH; ++y)
        HWY_DYNAMIC_DISPATCH(Stream)(f.color.c[ch].row(y), f.copy.c[ch].row(y), kW, sanitize);
    benchmark::ClobberMemory();
  }
}

void bm_downsample(benchmark::State& st) {
  Frame& f = frame();
  postfx::DepthOfField dof(settings());
  dof.apply(f.color.view(), f.depth.view(), f.out.view());
  std::size_t pass = 0;
  while (pass < dof.pass_names().size() && dof.pass_names()[pass] != "downsample") ++pass;
  if (pass == dof.pass_names().size()) {
    st.SkipWithError("the default method has no shared downsample");
    return;
  }
  const postfx::DepthOfField::FrameIo io{f.color.view(), f.depth.view(), f.out.view()};
  for (auto _ : st) {
    dof.run_pass(pass, io);
    benchmark::ClobberMemory();
  }
}

void bm_chain(benchmark::State& st) {
  Frame& f = frame();
  postfx::DepthOfField dof(settings());
  for (auto _ : st) {
    dof.apply(f.color.view(), f.depth.view(), f.out.view());
    benchmark::ClobberMemory();
  }
}

// Keeps each benchmark's CPU time per iteration for the ratios at the end: every benchmark
// here runs on one thread, so its CPU time is its work, also on a machine shared with others
// (where the wall clock counts the time it waited for a core).
class Collector : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ms;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (!r.error_occurred && r.iterations > 0)
        ms[r.run_name.function_name] = r.GetAdjustedCPUTime();  // in the unit set: ms
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace
}  // namespace bench

int main(int argc, char** argv) {
  using namespace bench;
  const std::string chain = "chain/" + postfx::default_method().name;
  auto add = [](const std::string& name, auto fn) {
    benchmark::RegisterBenchmark(name.c_str(), fn)->UseRealTime()->Unit(benchmark::kMillisecond);
  };
  add("sanitize/copy", [](benchmark::State& st) { bm_stream(st, false); });
  add("sanitize/sanitize", [](benchmark::State& st) { bm_stream(st, true); });
  add("pass/downsample", bm_downsample);
  add(chain, bm_chain);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::printf("best target %s, one thread, %dx%d\n", postfx::to_string(postfx::best_target()), kW,
              kH);
  Collector collector;
  benchmark::RunSpecifiedBenchmarks(&collector);
  auto& m = collector.ms;
  auto at = [&](const std::string& name) {
    const auto it = m.find(name);
    return it == m.end() ? NAN : it->second;
  };
  const double copy = at("sanitize/copy"), sanitize = at("sanitize/sanitize");
  const double down = at("pass/downsample"), whole = at(chain);
  if (std::isnan(copy) || std::isnan(sanitize) || std::isnan(down) || std::isnan(whole))
    return 0;  // filtered: no ratios
  const double arithmetic = sanitize - copy;
  std::printf(
      "\nCPU time: sanitising as a pass of its own: %.3f ms, %.1f %% of the %s chain (%.3f ms)\n"
      "its arithmetic alone (sanitize - copy): %.3f ms, %.1f %% of the downsample (%.3f ms), "
      "%.2f %% of the chain\n",
      sanitize, 100 * sanitize / whole, postfx::default_method().name.c_str(), whole, arithmetic,
      100 * arithmetic / down, down, 100 * arithmetic / whole);
  return 0;
}
#endif  // HWY_ONCE

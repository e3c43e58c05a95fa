// game_bench: the game's display tone map (linear HDR planes to 8-bit sRGB RGBA), per Highway
// target in one process, so the SIMD rows are read as a ratio to the scalar target's.
//   build/bench/game_bench [--benchmark_filter=display/.*/1280x720]
#include <benchmark/benchmark.h>
#include <hwy/highway.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "game/display_encode.h"

namespace {

void BM_Display(benchmark::State& state, std::int64_t target, int width, int height) {
  if ((hwy::SupportedTargets() & target) == 0) {
    state.SkipWithError("target not supported by this CPU");
    return;
  }
  const std::size_t n = static_cast<std::size_t>(width) * height;
  // HDR values around the display range, some above it, as a lit frame has.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> dist(0.0f, 1.4f);
  std::vector<float> r(n), g(n), b(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = dist(rng), g[i] = dist(rng), b[i] = dist(rng);
  std::vector<std::uint8_t> out(n * 4);
  hwy::SetSupportedTargetsForTest(target);
  for (auto _ : state) {
    for (int y = 0; y < height; ++y) {
      const std::size_t o = static_cast<std::size_t>(y) * width;
      game::encode_rgba8_row(r.data() + o, g.data() + o, b.data() + o, width, 1.0f,
                             out.data() + 4 * o);
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  hwy::SetSupportedTargetsForTest(0);
  state.counters["MP/s"] =
      benchmark::Counter(static_cast<double>(n) * state.iterations(), benchmark::Counter::kIsRate);
}

const bool registered = [] {
  const std::pair<const char*, std::int64_t> targets[] = {
      {"scalar", HWY_SCALAR}, {"sse4", HWY_SSE4}, {"avx2", HWY_AVX2}, {"avx512", HWY_AVX3}};
  for (const auto& [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}})
    for (const auto& [name, target] : targets)
      benchmark::RegisterBenchmark(
          ("display/" + std::string(name) + "/" + std::to_string(w) + "x" + std::to_string(h))
              .c_str(),
          BM_Display, target, w, h)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  return true;
}();

}  // namespace

BENCHMARK_MAIN();

// Benchmarks of the postfx depth-of-field chain: every pass x method x target x resolution,
// the whole chain, cost against pixels and against kernel radius, plus the machine's peak
// FMA rate and memory bandwidth for context. See bench/run.sh and bench/summarize.py.
//
// Names: pass/<pass>/<preset>/<target>/<W>x<H>/threads:<n> (the shared passes as
// pass/<pass>/any/...), chain/<preset>/<target>/..., linear/pixels/<preset>/...,
// linear/<param>/<method>-<param><value>/..., peak/fma/<target>/threads:<n>,
// mem/{copy,triad}/threads:<n>. Methods, presets and pass names all come from the postfx
// registry (postfx::methods(), DepthOfField::pass_names()); a pass name's spaces become _.
// Every benchmark is timed by wall clock (so Google Benchmark appends /real_time).
//
// floor_ratio (every chain row, linear/ rows included): the row's ms per frame over its floor,
// floor_ms = useful FMAs / peak FMA rate + compulsory bytes / triad bandwidth, the model in
// bench/chain_floor.cpp. Both rates are measured at start-up in this process: the peak at
// the row's own target and thread count (a scalar row's floor uses the scalar reference's
// one-lane peak, an avx2 row the AVX2 peak), the triad over 64 MiB arrays at the row's
// thread count. 1 would be a chain at the machine's limit.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <unistd.h>  // sysconf

#include "chain_floor.h"
#include "peak_fma.h"
#include "postfx/dof.h"
#include "postfx/image.h"

#ifndef BOKEH_BUILD_TYPE
#define BOKEH_BUILD_TYPE "unknown"
#endif

namespace {

using postfx::DepthOfField;
using postfx::DofSettings;
using postfx::Target;

// ---------------------------------------------------------------------------------------
// The synthetic frame: a street at dusk. Sky at +inf, a skyline of lit windows far away, a
// paved ground plane receding from 2 m to the horizon, lamp posts standing in the focus
// plane (5 m), a box at 10 m and a glossy sphere 1.2-1.55 m from the camera. Linear HDR
// colour with texture everywhere and a few very bright lamps and highlights. Everything is
// a pure function of the pixel's position relative to the frame height, so every
// resolution shows the same scene and the same frame comes out on every run.

constexpr float kFocusM = 5.0f;
constexpr float kHorizon = 0.40f;     // in frame heights from the top
constexpr float kGroundNearM = 2.0f;  // ground depth at the bottom row

std::uint32_t hash(std::uint32_t x, std::uint32_t y, std::uint32_t seed) {
  std::uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}
float hash01(int x, int y, std::uint32_t seed) {
  return static_cast<float>(
             hash(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y), seed) >> 8) *
         (1.0f / 16777216.0f);
}

// Smooth value noise in [0, 1] and a three-octave sum of it.
float value_noise(float x, float y, std::uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const float a = hash01(ix, iy, seed), b = hash01(ix + 1, iy, seed);
  const float c = hash01(ix, iy + 1, seed), d = hash01(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}
float fbm(float x, float y, std::uint32_t seed) {
  return 0.5f * value_noise(x, y, seed) + 0.3f * value_noise(2.1f * x, 2.1f * y, seed + 1) +
         0.2f * value_noise(4.3f * x, 4.3f * y, seed + 2);
}

struct Sample {
  float r, g, b, z;
};

// Row (in frame heights) where the ground plane reaches depth z.
float ground_row(float z) {
  return kHorizon + kGroundNearM * (1.0f - kHorizon) / z;
}

// A small round light: intensity at distance d from its centre, radius rad.
float lamp(float d, float rad) {
  return d < rad ? 1.0f - 0.5f * (d / rad) * (d / rad) : 0.0f;
}

// X, Y: position in frame heights (Y down); aspect: width / height.
Sample scene(float X, float Y, float aspect) {
  const float inf = std::numeric_limits<float>::infinity();

  // Glossy red sphere, near the camera, lower right.
  {
    const float cx = 0.84f * aspect, cy = 0.80f, rad = 0.19f;
    const float dx = (X - cx) / rad, dy = (Y - cy) / rad, d2 = dx * dx + dy * dy;
    if (d2 < 1.0f) {
      const float nz = std::sqrt(1.0f - d2);
      const float diffuse = std::max(0.0f, -0.5f * dx - 0.6f * dy + 0.62f * nz);
      const float grain = 0.85f + 0.3f * fbm(X * 90.0f, Y * 90.0f, 11);
      // A sharp specular highlight of the lamps behind the camera: a very bright spot.
      const float hx = dx + 0.35f, hy = dy + 0.4f, spec = std::exp(-(hx * hx + hy * hy) * 400.0f);
      const float s = 250.0f * spec;
      return {0.9f * diffuse * grain + 0.02f + s, 0.08f * diffuse * grain + 0.01f + s,
              0.05f * diffuse * grain + 0.01f + 0.9f * s, 1.2f + 0.35f * (1.0f - nz)};
    }
  }

  // Lamp posts in the focus plane, each with a bright lamp on top.
  for (float px : {0.22f, 0.47f}) {
    const float x0 = px * aspect, half_w = 0.012f, foot = ground_row(kFocusM), top = foot - 0.42f;
    const float lx = X - x0, ly = Y - (top - 0.02f);
    const float light = lamp(std::sqrt(lx * lx + ly * ly), 0.018f);
    if (light > 0) return {400.0f * light, 330.0f * light, 220.0f * light, kFocusM};
    if (std::abs(X - x0) < half_w && Y > top && Y < foot) {
      const float stripe = 0.7f + 0.3f * std::sin((X - x0) / half_w * 3.0f);
      const float rust = fbm(X * 200.0f, Y * 60.0f, 21);
      return {(0.06f + 0.1f * rust) * stripe, (0.22f + 0.05f * rust) * stripe, 0.10f * stripe,
              kFocusM};
    }
  }

  // An orange crate at 10 m.
  {
    const float foot = ground_row(10.0f), x0 = 0.62f * aspect, x1 = 0.70f * aspect;
    if (X > x0 && X < x1 && Y > foot - 0.09f && Y < foot) {
      const float plank = std::fmod((Y - foot) * 140.0f + 100.0f, 1.0f) < 0.12f ? 0.4f : 1.0f;
      const float wood = 0.7f + 0.3f * fbm(X * 300.0f, Y * 25.0f, 31);
      return {1.1f * plank * wood, 0.45f * plank * wood, 0.12f * plank * wood, 10.0f};
    }
  }

  if (Y >= kHorizon) {
    // Paving receding to the horizon: 0.5 m tiles in world space, fading with distance.
    const float z =
        std::min(kGroundNearM * (1.0f - kHorizon) / std::max(Y - kHorizon, 1e-6f), 2000.0f);
    const float wx = (X - 0.5f * aspect) * z * 36.0f / (85.0f * aspect);  // metres across
    const bool odd =
        (static_cast<long>(std::floor(wx / 0.5f)) + static_cast<long>(std::floor(z / 0.5f))) & 1;
    const float contrast = std::min(1.0f, 6.0f / z);
    const float tile = 1.0f + (odd ? 0.25f : -0.25f) * contrast;
    const float grit = 0.8f + 0.4f * fbm(wx * 8.0f, z * 8.0f, 41);
    const float wet = 0.12f * std::exp(-std::abs(wx - 1.2f) * 2.0f) * std::min(1.0f, z / 20.0f);
    return {0.22f * tile * grit + wet, 0.19f * tile * grit + wet, 0.16f * tile * grit + 1.3f * wet,
            z};
  }

  // Skyline at 150 m: blocks of random height with a few lit windows.
  {
    const float block_w = 0.07f;
    const int block = static_cast<int>(std::floor(X / block_w));
    const float height = 0.05f + 0.12f * hash01(block, 0, 51);
    if (Y > kHorizon - height) {
      const float wx = X / 0.009f, wy = (kHorizon - Y) / 0.014f;
      const int cx = static_cast<int>(std::floor(wx)), cy = static_cast<int>(std::floor(wy));
      const bool in_window = wx - cx > 0.25f && wx - cx < 0.75f && wy - cy > 0.2f && wy - cy < 0.7f;
      const float lit = hash01(cx, cy, 52);
      const float wall = 0.05f + 0.04f * fbm(X * 150.0f, Y * 150.0f, 53);
      if (in_window && lit < 0.05f) {
        const float e = 20.0f + 60.0f * hash01(cx, cy, 54);
        return {e, 0.75f * e, 0.45f * e, 150.0f};
      }
      return {wall, wall * 1.05f, wall * 1.3f, 150.0f};
    }
  }

  // Dusk sky with clouds and two very bright beacons on it.
  const float t = Y / kHorizon;
  const float cloud = fbm(X * 6.0f, Y * 14.0f, 61);
  float r = 0.5f + 2.2f * t, g = 0.6f + 1.5f * t, b = 1.6f + 0.4f * t;
  const float c = std::max(0.0f, cloud - 0.45f) * 3.0f;
  r += c * 1.5f;
  g += c * 1.2f;
  b += c * 1.0f;
  for (const auto& [bx, by] : {std::pair{0.12f, 0.10f}, std::pair{0.66f, 0.16f}}) {
    const float dx = X - bx * aspect, dy = Y - by;
    const float e = 500.0f * lamp(std::sqrt(dx * dx + dy * dy), 0.006f);
    r += e;
    g += e * 0.2f;
    b += e * 0.15f;
  }
  return {r, g, b, inf};
}

struct Frame {
  postfx::RgbImage color, out;
  postfx::Plane depth;
};

Frame& frame(int w, int h) {
  static std::map<std::pair<int, int>, std::unique_ptr<Frame>> cache;
  auto& slot = cache[{w, h}];
  if (!slot) {
    slot = std::make_unique<Frame>();
    Frame& f = *slot;
    f.color = postfx::RgbImage(w, h);
    f.out = postfx::RgbImage(w, h);
    f.depth = postfx::Plane(w, h);
    const float aspect = static_cast<float>(w) / static_cast<float>(h),
                inv_h = 1.0f / static_cast<float>(h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Sample s = scene((static_cast<float>(x) + 0.5f) * inv_h,
                               (static_cast<float>(y) + 0.5f) * inv_h, aspect);
        f.color.c[0].at(x, y) = s.r;
        f.color.c[1].at(x, y) = s.g;
        f.color.c[2].at(x, y) = s.b;
        f.depth.at(x, y) = s.z;
      }
    f.out.c[0].fill(0.0f);
    f.out.c[1].fill(0.0f);
    f.out.c[2].fill(0.0f);
  }
  return *slot;
}

// 85 mm at f/2.4 focused at 5 m on a 36 mm sensor: the CoC reaches 32.7 px at infinity
// 1920 px wide (clamped to 32), 0 on the focus band and the lamp posts, -32 (clamped) on
// the sphere and the nearest ground.
postfx::CocSettings coc_settings() {
  postfx::CocSettings c;
  c.model = postfx::CocModelKind::ThinLens;
  c.lens.focal_length_mm = 85.0f;
  c.lens.f_number = 2.4f;
  c.lens.focus_m = kFocusM;
  c.lens.sensor_width_mm = 36.0f;
  c.max_coc_px = 32.0f;
  return c;
}

// ---------------------------------------------------------------------------------------
// What is measured: a registry method with some parameters, named by its preset.

struct MethodSpec {
  std::string name;  // the preset's name, or "<method>-<param><value>" for a sweep
  const postfx::MethodInfo* method = nullptr;
  postfx::MethodParams params;
};

MethodSpec from_preset(const postfx::MethodInfo& m, const postfx::Preset& p) {
  return {p.name, &m, p.values};
}

// The method's "medium" tier preset, else its first, else its defaults under its own name.
MethodSpec representative(const postfx::MethodInfo& m) {
  if (const postfx::Preset* p = postfx::find_tier(m, "medium")) return from_preset(m, *p);
  if (!m.presets.empty()) return from_preset(m, m.presets.front());
  return {m.name, &m, {}};
}

DofSettings settings_for(const MethodSpec& m, Target target, int threads) {
  DofSettings s;
  s.coc = coc_settings();
  s.method = m.method->name;
  s.params = m.params;
  s.target = target;
  s.threads = threads;
  return s;
}

// "blur x" -> "blur_x": benchmark names are split on '/' and read by scripts.
std::string bench_name(std::string pass) {
  for (char& c : pass)
    if (c == ' ' || c == '/') c = '_';
  return pass;
}

// The passes every method runs, around the method's own, by name: the byte and flop models
// below take a method's own downsample or composite (layered's) for the shared one.
bool shared_pass(const std::string& name) {
  return name == "coc" || name == "downsample" || name == "composite";
}

using bench::quarter_pixels;

// Useful flops of a method's blur or gather pass (2 per FMA), from the model in
// bench/chain_floor.cpp; 0 for the shared passes and the passes the model leaves out.
double conv_flops(const MethodSpec& m, int w, int h, const std::string& pass) {
  if (shared_pass(pass)) return 0;
  return 2 * bench::pass_fmas(*m.method, m.params, w, h, pass);
}

// Least bytes a pass must read and write (each buffer touched once, no write-allocate). The
// method's passes: the first reads the quarter-res colour and CoC and writes its
// intermediate (6 planes per component with `components`, else 3), the last reads that and
// the CoC and writes 3 planes; a single pass reads 4 and writes 3.
double pass_bytes(const MethodSpec& m, int w, int h, const std::string& pass,
                  const std::vector<std::string>& passes) {
  const double P = static_cast<double>(w) * h, Q = quarter_pixels(w, h), f = sizeof(float);
  if (pass == "coc") return 2 * P * f;
  if (pass == "downsample") return 4 * P * f + 4 * Q * f;
  if (pass == "composite") return 7 * P * f + 3 * Q * f;
  std::vector<std::string> own;
  for (const std::string& p : passes)
    if (!shared_pass(p)) own.push_back(p);
  if (own.size() == 1) return 7 * Q * f;
  const double between = postfx::find_param(*m.method, "components")
                             ? 6 * postfx::param_value(*m.method, m.params, "components")
                             : 3;
  if (pass == own.front()) return (4 + between) * Q * f;
  if (pass == own.back()) return (between + 1 + 3) * Q * f;
  return (2 * between + 1) * Q * f;
}

// ---------------------------------------------------------------------------------------
// Threads for the micro-benchmarks (the DoF passes use postfx's own pool).

template <class F>
void run_threads(int n, F&& fn) {
  std::vector<std::thread> team;
  for (int i = 1; i < n; ++i) team.emplace_back([&fn, i] { fn(i); });
  fn(0);
  for (auto& t : team) t.join();
}

double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Peak FMA GFLOP/s per (target, threads), measured once at start-up: best of 10 runs of
// 7-15 ms per thread, so a neighbour's brief load does not drag it down. The machine's peak
// for n threads is the best target's.
std::map<std::pair<Target, int>, double> g_peak;

constexpr std::int64_t kPeakRounds = std::int64_t{1} << 22;

double measure_peak(Target t, int threads) {
  std::vector<float> sink(static_cast<std::size_t>(threads) * 16);
  double best = 0;
  for (int rep = 0; rep < 10; ++rep) {
    std::vector<double> flops(static_cast<std::size_t>(threads));
    const double t0 = seconds_now();
    run_threads(threads, [&](int i) {
      flops[static_cast<std::size_t>(i)] =
          bench::fma_loop(t, kPeakRounds, &sink[static_cast<std::size_t>(i) * 16]);
    });
    const double dt = seconds_now() - t0;
    double total = 0;
    for (double f : flops) total += f;
    best = std::max(best, total / dt * 1e-9);
  }
  benchmark::DoNotOptimize(sink.data());
  return best;
}

double peak_for(Target t, int threads) {
  const auto it = g_peak.find({t, threads});
  return it == g_peak.end() ? 0.0 : it->second;
}

double machine_peak(int threads) {
  double best = 0;
  for (const auto& [key, gflops] : g_peak)
    if (key.second == threads) best = std::max(best, gflops);
  return best;
}

// ---------------------------------------------------------------------------------------
// Benchmarks.

// Derived counters are computed from the loop's own wall-clock time, so they are plain
// values (Google Benchmark's rate counters would print every one of them with a "/s").
struct LoopClock {
  double t0 = seconds_now();
  double seconds() const { return seconds_now() - t0; }
};

// GFLOP/s and its fractions of the measured peak, from `flops` per iteration.
void set_flop_counters(benchmark::State& st, double flops, double secs, Target t, int threads) {
  if (flops <= 0 || secs <= 0) return;
  const double gflops = flops * static_cast<double>(st.iterations()) / secs * 1e-9;
  st.counters["GFLOP/s"] = gflops;
  if (const double peak = machine_peak(threads); peak > 0)
    st.counters["fraction_of_peak"] = gflops / peak;
  if (const double peak = peak_for(t, threads); peak > 0)
    st.counters["fraction_of_target_peak"] = gflops / peak;
}

// Per-iteration amount -> rate per second, scaled (1e-6: mega, 1e-9: giga).
double rate(const benchmark::State& st, double per_iter, double secs, double scale) {
  return secs > 0 ? per_iter * static_cast<double>(st.iterations()) / secs * scale : 0.0;
}

void bm_peak(benchmark::State& st, Target t, int threads) {
  constexpr std::int64_t rounds = kPeakRounds;  // 7-15 ms per thread: thread start-up is noise
  std::vector<float> sink(static_cast<std::size_t>(threads) * 16);
  const LoopClock clock;
  for (auto _ : st) {
    run_threads(threads, [&](int i) {
      bench::fma_loop(t, rounds, &sink[static_cast<std::size_t>(i) * 16]);
    });
  }
  const double secs = clock.seconds();
  const double per_iter = static_cast<double>(rounds) * bench::fma_accumulators(t) *
                          bench::fma_lanes(t) * 2.0 * threads;
  st.counters["GFLOP/s"] = rate(st, per_iter, secs, 1e-9);
  st.counters["lanes"] = bench::fma_lanes(t);
  st.counters["accumulators"] = bench::fma_accumulators(t);
  benchmark::DoNotOptimize(sink.data());
}

// STREAM-style copy and triad over 64 MiB arrays (far beyond the caches); bytes counted
// the STREAM way (2 and 3 arrays per pass, no write-allocate traffic).
constexpr std::size_t kStreamFloats = std::size_t{1} << 24;
std::vector<float>& stream_array(int which) {
  static std::vector<float> arrays[3];
  auto& a = arrays[which];
  if (a.empty()) a.assign(kStreamFloats, 1.0f + static_cast<float>(which));
  return a;
}

double stream_bytes(bool triad) {
  return static_cast<double>(kStreamFloats) * sizeof(float) * (triad ? 3 : 2);
}

// One pass of copy (a = b) or triad (a = b + s c) over the arrays, split across `threads`.
void stream_pass(bool triad, int threads) {
  float* a = stream_array(0).data();
  const float* b = stream_array(1).data();
  const float* c = stream_array(2).data();
  const float s = 0.5f;
  run_threads(threads, [&](int i) {
    const std::size_t lo =
        kStreamFloats * static_cast<std::size_t>(i) / static_cast<std::size_t>(threads);
    const std::size_t hi =
        kStreamFloats * static_cast<std::size_t>(i + 1) / static_cast<std::size_t>(threads);
    if (triad)
      for (std::size_t k = lo; k < hi; ++k) a[k] = b[k] + s * c[k];
    else
      for (std::size_t k = lo; k < hi; ++k) a[k] = b[k];
  });
  benchmark::ClobberMemory();
}

void bm_stream(benchmark::State& st, bool triad, int threads) {
  const LoopClock clock;
  for (auto _ : st) stream_pass(triad, threads);
  const double secs = clock.seconds();
  st.counters["GB/s"] = rate(st, stream_bytes(triad), secs, 1e-9);
}

// Triad GB/s per thread count, measured once at start-up as the peak is (best of 10 passes
// after one that faults the arrays in): the bandwidth term of the chains' floor.
std::map<int, double> g_triad;

double measure_triad(int threads) {
  stream_pass(true, threads);
  double best = 0;
  for (int rep = 0; rep < 10; ++rep) {
    const double t0 = seconds_now();
    stream_pass(true, threads);
    const double dt = seconds_now() - t0;
    if (dt > 0) best = std::max(best, stream_bytes(true) / dt * 1e-9);
  }
  return best;
}

double triad_for(int threads) {
  const auto it = g_triad.find(threads);
  return it == g_triad.end() ? 0.0 : it->second;
}

// The floor of a chain at its own target and thread count (bench/chain_floor.h): its useful
// FMAs at that target's measured peak plus its compulsory bytes at the measured triad
// bandwidth; 0 when either was not measured or the method has no model.
double chain_floor_seconds(const MethodSpec& m, Target t, int threads, int w, int h,
                           const std::vector<std::string>& passes) {
  if (!bench::floor_modelled(*m.method)) return 0;
  return bench::floor_seconds(bench::chain_fmas(*m.method, m.params, w, h, passes),
                              bench::chain_bytes(w, h), peak_for(t, threads), triad_for(threads));
}

// One DepthOfField at a time, kept while consecutive benchmarks (and the library's repeated
// calls of one benchmark) use the same settings and size. Created with its first frame
// already run through apply(), so every intermediate any pass reads is valid.
DepthOfField& prepared(const MethodSpec& m, Target t, int threads, int w, int h) {
  static std::string key;
  static std::unique_ptr<DepthOfField> dof;
  const std::string k = m.name + "/" + postfx::to_string(t) + "/" + std::to_string(threads) + "/" +
                        std::to_string(w) + "x" + std::to_string(h);
  if (k != key || !dof) {
    dof.reset();
    key.clear();
    dof = std::make_unique<DepthOfField>(settings_for(m, t, threads));
    Frame& f = frame(w, h);
    dof->apply(f.color.view(), f.depth.view(), f.out.view());
    key = k;
  }
  return *dof;
}

void bm_pass(benchmark::State& st, const MethodSpec& m, Target t, int threads, int w, int h,
             std::size_t pass) {
  Frame& f = frame(w, h);
  DepthOfField& dof = prepared(m, t, threads, w, h);
  const DepthOfField::FrameIo io{f.color.view(), f.depth.view(), f.out.view()};
  const LoopClock clock;
  for (auto _ : st) {
    dof.run_pass(pass, io);
    benchmark::ClobberMemory();
  }
  const double secs = clock.seconds();
  const double pixels = static_cast<double>(w) * h;
  const std::string& name = dof.pass_names()[pass];
  st.counters["MP/s"] = rate(st, pixels, secs, 1e-6);
  st.counters["GB/s"] = rate(st, pass_bytes(m, w, h, name, dof.pass_names()), secs, 1e-9);
  set_flop_counters(st, conv_flops(m, w, h, name), secs, t, threads);
}

void bm_chain(benchmark::State& st, const MethodSpec& m, Target t, int threads, int w, int h) {
  Frame& f = frame(w, h);
  DepthOfField& dof = prepared(m, t, threads, w, h);
  const postfx::ConstRgbView color = f.color.view();
  const postfx::ConstImageView depth = f.depth.view();
  const postfx::RgbView out = f.out.view();
  const LoopClock clock;
  for (auto _ : st) {
    dof.apply(color, depth, out);
    benchmark::ClobberMemory();
  }
  const double secs = clock.seconds();
  const double pixels = static_cast<double>(w) * h;
  st.counters["MP/s"] = rate(st, pixels, secs, 1e-6);
  st.counters["ns_per_px"] = secs / (static_cast<double>(st.iterations()) * pixels) * 1e9;
  // The convolution passes' useful flops over the whole frame's time.
  double flops = 0;
  for (const std::string& p : dof.pass_names()) flops += conv_flops(m, w, h, p);
  set_flop_counters(st, flops, secs, t, threads);
  if (const double floor = chain_floor_seconds(m, t, threads, w, h, dof.pass_names());
      floor > 0 && secs > 0) {
    const double per_frame = secs / static_cast<double>(st.iterations());
    st.counters["floor_ms"] = floor * 1e3;
    st.counters["floor_ratio"] = per_frame / floor;
  }
  const auto bytes = static_cast<double>(dof.working_bytes());
  st.counters["working_bytes"] = bytes;
  st.counters["working_MB"] = bytes * 1e-6;
}

// ---------------------------------------------------------------------------------------
// Start-up report.

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

// Per-core cache sizes as CPUID reports them (glibc's sysconf); Google Benchmark finds none
// in some virtual machines.
std::string cache_sizes() {
  const long l1 = sysconf(_SC_LEVEL1_DCACHE_SIZE), l2 = sysconf(_SC_LEVEL2_CACHE_SIZE);
  const long l3 = sysconf(_SC_LEVEL3_CACHE_SIZE);
  auto kib = [](long b) { return b > 0 ? std::to_string(b / 1024) + " KiB" : std::string("?"); };
  return "L1d " + kib(l1) + ", L2 " + kib(l2) + ", L3 " + kib(l3);
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string size_name(int w, int h) {
  return std::to_string(w) + "x" + std::to_string(h);
}

// Every preset of every method: its buffers at two sizes (README: working memory), on the
// best target with 2 threads (a rolling band per thread) and the benchmarks' 32 px clamp.
void print_working_memory() {
  std::fprintf(stderr,
               "\nWorking memory: DepthOfField::working_bytes() (MB = 1e6 bytes), %s, 2 "
               "threads\n",
               postfx::to_string(postfx::best_target()));
  std::fprintf(stderr, "  %-22s %11s %11s\n", "preset", "1280x720", "1920x1080");
  for (const postfx::MethodInfo* method : postfx::methods())
    for (const postfx::Preset& preset : method->presets) {
      const MethodSpec m = from_preset(*method, preset);
      double mb[2] = {0, 0};
      int i = 0;
      for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}}) {
        DepthOfField dof(settings_for(m, postfx::best_target(), 2));
        dof.prepare(w, h);
        mb[i++] = static_cast<double>(dof.working_bytes()) * 1e-6;
      }
      std::fprintf(stderr, "  %-22s %8.2f MB %8.2f MB\n", m.name.c_str(), mb[0], mb[1]);
      benchmark::AddCustomContext("working_MB_1280x720_" + m.name, fixed(mb[0], 3));
      benchmark::AddCustomContext("working_MB_1920x1080_" + m.name, fixed(mb[1], 3));
    }
}

// Every preset's floor (bench/chain_floor.h) at the best target's peak and the triad bandwidth
// measured at start-up, at the sizes and thread counts the chain rows run; each chain row's
// floor_ratio divides by the floor at its own target instead.
void print_floor_table() {
  const Target best = postfx::best_target();
  std::fprintf(stderr,
               "\nChain floor: useful FMAs at the %s peak + compulsory bytes (colour and depth in, "
               "colour out,\n28 B a pixel) at the triad bandwidth; floor_ratio = ms / floor at "
               "the row's own target.\n",
               postfx::to_string(best));
  std::fprintf(stderr, "  %-22s %11s %9s %9s %9s %9s %9s\n", "preset", "MFMA 1080p", "MB 1080p",
               "720p t1", "720p t2", "1080p t1", "1080p t2");
  for (const postfx::MethodInfo* method : postfx::methods()) {
    if (!bench::floor_modelled(*method)) continue;
    for (const postfx::Preset& preset : method->presets) {
      const MethodSpec m = from_preset(*method, preset);
      const std::vector<std::string> passes =
          DepthOfField(settings_for(m, Target::Scalar, 1)).pass_names();
      std::string cells;
      for (auto [w, h] : {std::pair{1280, 720}, std::pair{1920, 1080}})
        for (int threads : {1, 2}) {
          const double ms = chain_floor_seconds(m, best, threads, w, h, passes) * 1e3;
          char cell[32];
          if (ms > 0)
            std::snprintf(cell, sizeof cell, " %6.2f ms", ms);
          else
            std::snprintf(cell, sizeof cell, " %9s", "-");
          cells += cell;
          benchmark::AddCustomContext(
              "floor_ms_" + m.name + "_" + size_name(w, h) + "_threads" + std::to_string(threads),
              fixed(ms, 3));
        }
      std::fprintf(stderr, "  %-22s %11.1f %9.1f%s\n", m.name.c_str(),
                   bench::chain_fmas(*method, m.params, 1920, 1080, passes) * 1e-6,
                   bench::chain_bytes(1920, 1080) * 1e-6, cells.c_str());
    }
  }
}

void print_header() {
  const std::string cpu = cpu_model();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const Target best = postfx::best_target();
  std::string targets;
  for (Target t : postfx::available_targets())
    targets += std::string(targets.empty() ? "" : ",") + postfx::to_string(t);
  std::fprintf(stderr, "postfx_bench  %s\n", utc_now().c_str());
  std::fprintf(stderr, "  cpu:         %s, %u hardware threads\n", cpu.c_str(), cores);
  std::fprintf(stderr, "  caches:      %s (CPUID)\n", cache_sizes().c_str());
  std::fprintf(stderr, "  build:       %s, %s\n", BOKEH_BUILD_TYPE, __VERSION__);
  std::fprintf(stderr, "  targets:     %s (best: %s)\n", targets.c_str(), postfx::to_string(best));
  std::fprintf(stderr,
               "  frame:       synthetic street, 85 mm f/2.4 focused at %.0f m, max CoC 32 px "
               "(%.1f px at infinity 1920 wide)\n",
               static_cast<double>(kFocusM),
               static_cast<double>(postfx::thin_lens_scale_px(coc_settings().lens, 1920)));
  benchmark::AddCustomContext("cpu_model", cpu);
  benchmark::AddCustomContext("hardware_threads", std::to_string(cores));
  benchmark::AddCustomContext("caches_cpuid", cache_sizes());
  benchmark::AddCustomContext("postfx_build_type", BOKEH_BUILD_TYPE);
  benchmark::AddCustomContext("compiler", __VERSION__);
  benchmark::AddCustomContext("date_utc", utc_now());
  benchmark::AddCustomContext("available_targets", targets);
  benchmark::AddCustomContext("best_target", postfx::to_string(best));
  std::fprintf(stderr,
               "  (Google Benchmark's own 'Library was built as DEBUG' warning, if shown, is about "
               "Debian's\n"
               "   libbenchmark build, not about postfx.)\n");
  if (std::string(BOKEH_BUILD_TYPE) != "Release")
    std::fprintf(
        stderr,
        "  WARNING: postfx_bench was not built as Release; timings are not representative\n");

  std::fprintf(stderr,
               "\nPeak FMA rate (independent accumulators in registers, best of 10 x 7-15 ms):\n");
  for (Target t : postfx::available_targets()) {
    if (!bench::fma_available(t)) continue;
    for (int threads : {1, 2}) {
      const double g = measure_peak(t, threads);
      g_peak[{t, threads}] = g;
      std::fprintf(stderr, "  %-10s threads:%d %8.1f GFLOP/s  (%d lanes x %d accumulators)\n",
                   postfx::to_string(t), threads, g, bench::fma_lanes(t),
                   bench::fma_accumulators(t));
      benchmark::AddCustomContext(
          std::string("peak_gflops_") + postfx::to_string(t) + "_threads" + std::to_string(threads),
          fixed(g, 2));
    }
  }
  for (int threads : {1, 2}) {
    std::fprintf(stderr,
                 "  machine peak, threads:%d: %.1f GFLOP/s (fraction_of_peak divides by this)\n",
                 threads, machine_peak(threads));
    benchmark::AddCustomContext("peak_gflops_threads" + std::to_string(threads),
                                fixed(machine_peak(threads), 2));
  }
  if (machine_peak(2) < 1.6 * machine_peak(1) && cores >= 2)
    std::fprintf(stderr,
                 "  WARNING: two threads reach only %.2fx one thread's peak: something else is "
                 "probably\n  using the CPU, and every threads:2 result below will be low.\n",
                 machine_peak(2) / machine_peak(1));
  std::fprintf(
      stderr,
      "\nTriad bandwidth (a = b + s c, 64 MiB arrays, best of 10 passes, bytes counted the "
      "STREAM way):\n");
  for (int threads : {1, 2}) {
    const double g = measure_triad(threads);
    g_triad[threads] = g;
    std::fprintf(stderr, "  threads:%d %8.1f GB/s (the chains' floor divides by this)\n", threads,
                 g);
    benchmark::AddCustomContext("triad_gbs_threads" + std::to_string(threads), fixed(g, 2));
  }
  print_floor_table();
  print_working_memory();
  std::fprintf(stderr, "\n");
}

// The whole chain against the blurred area: the bench frame through a lens stopped down to
// f_number, so fewer pixels are out of focus, at 2 threads on the best target. blurred_share
// is the share of pixels whose CoC is half a pixel or more (the layered method copies a tile
// whose pixels are all below that); a method whose in-focus pixels cost nothing has a time
// proportional to it (README, "Cost against work").
void bm_area(benchmark::State& st, const MethodSpec& m, float f_number, int w, int h) {
  Frame& f = frame(w, h);
  DofSettings s = settings_for(m, postfx::best_target(), 2);
  s.coc.lens.f_number = f_number;
  DepthOfField dof(s);
  dof.apply(f.color.view(), f.depth.view(), f.out.view());
  postfx::Plane coc(w, h);
  postfx::coc_map(s.coc, f.depth.view(), coc.view());
  std::size_t blurred = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) blurred += std::abs(coc.at(x, y)) >= 0.5f ? 1 : 0;
  const LoopClock clock;
  for (auto _ : st) {
    dof.apply(f.color.view(), f.depth.view(), f.out.view());
    benchmark::ClobberMemory();
  }
  st.counters["blurred_share"] = static_cast<double>(blurred) / (static_cast<double>(w) * h);
  st.counters["ms_per_frame"] = clock.seconds() * 1e3 / static_cast<double>(st.iterations());
}

// ---------------------------------------------------------------------------------------
// Registration.

template <class Fn>
void add(const std::string& name, Fn&& fn) {
  benchmark::RegisterBenchmark(name.c_str(), std::forward<Fn>(fn))
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

void register_all() {
  const std::vector<Target> targets = postfx::available_targets();
  const Target best = postfx::best_target();
  const std::pair<int, int> sizes[] = {{1280, 720}, {1920, 1080}};
  const int thread_counts[] = {1, 2};

  for (Target t : targets) {
    if (!bench::fma_available(t)) continue;
    for (int n : thread_counts)
      add(std::string("peak/fma/") + postfx::to_string(t) + "/threads:" + std::to_string(n),
          [t, n](benchmark::State& st) { bm_peak(st, t, n); });
  }
  for (int n : thread_counts) {
    add("mem/copy/threads:" + std::to_string(n),
        [n](benchmark::State& st) { bm_stream(st, false, n); });
    add("mem/triad/threads:" + std::to_string(n),
        [n](benchmark::State& st) { bm_stream(st, true, n); });
  }

  // Cost against the blurred area: each method's representative preset, 1920x1080.
  for (const postfx::MethodInfo* m : postfx::methods())
    for (const float fn : {2.4f, 8.0f, 32.0f, 64.0f, 128.0f, 256.0f}) {
      const MethodSpec spec = representative(*m);
      add("area/" + spec.name + "/1920x1080/f:" + fixed(fn, 1),
          [spec, fn](benchmark::State& st) { bm_area(st, spec, fn, 1920, 1080); });
    }

  // Passes of each method's representative preset, grouped so consecutive benchmarks share
  // one prepared DepthOfField; the shared passes once per target, size and thread count.
  std::vector<MethodSpec> pass_methods;
  for (const postfx::MethodInfo* m : postfx::methods()) pass_methods.push_back(representative(*m));
  for (auto [w, h] : sizes)
    for (Target t : targets)
      for (int n : thread_counts) {
        const std::string tail = std::string("/") + postfx::to_string(t) + "/" + size_name(w, h) +
                                 "/threads:" + std::to_string(n);
        bool first = true;
        for (const MethodSpec& m : pass_methods) {
          const DepthOfField probe(settings_for(m, Target::Scalar, 1));
          const std::vector<std::string>& names = probe.pass_names();
          for (std::size_t i = 0; i < names.size(); ++i) {
            // A method's own downsample or composite is its row, not the shared pass's.
            const bool any = probe.pass_is_shared(i);
            if (any && !first) continue;  // method-independent: measured with the first method
            add("pass/" + bench_name(names[i]) + "/" + (any ? "any" : m.name) + tail,
                [m, t, n, w = w, h = h, i](benchmark::State& st) {
                  bm_pass(st, m, t, n, w, h, i);
                });
          }
          first = false;
        }
      }

  // The whole chain: every preset on the targets summarize.py's main table shows (the best
  // and AVX2), the quality tiers' presets on the others; the scalar reference at 1280x720 only.
  for (auto [w, h] : sizes)
    for (Target t : targets) {
      if (t == Target::Scalar && w != 1280) continue;
      const bool key_target = t == best || t == Target::Avx2;
      for (int n : thread_counts)
        for (const postfx::MethodInfo* method : postfx::methods())
          for (const postfx::Preset& preset : method->presets) {
            if (!key_target && preset.tier.empty()) continue;
            const MethodSpec m = from_preset(*method, preset);
            add("chain/" + m.name + "/" + postfx::to_string(t) + "/" + size_name(w, h) +
                    "/threads:" + std::to_string(n),
                [m, t, n, w = w, h = h](benchmark::State& st) { bm_chain(st, m, t, n, w, h); });
          }
    }

  // Linearity, best target, one thread: cost against pixels (each method's representative
  // preset), and against the parameter each method's quality tiers change, at the tiers'
  // values and twice the top one where the range allows.
  const std::pair<int, int> lin_sizes[] = {{640, 360}, {1280, 720}, {1920, 1080}, {2560, 1440}};
  for (const MethodSpec& m : pass_methods)
    for (auto [w, h] : lin_sizes)
      add("linear/pixels/" + m.name + "/" + postfx::to_string(best) + "/" + size_name(w, h) +
              "/threads:1",
          [m, best, w = w, h = h](benchmark::State& st) { bm_chain(st, m, best, 1, w, h); });
  for (const postfx::MethodInfo* method : postfx::methods()) {
    const postfx::Preset* lo = postfx::find_tier(*method, "low");
    const postfx::Preset* hi = postfx::find_tier(*method, "high");
    if (!lo || !hi) continue;
    for (const postfx::ParamSpec& p : method->params) {
      if (p.kind != postfx::ParamKind::Integer && p.kind != postfx::ParamKind::OddInteger) continue;
      const double a = postfx::param_value(*method, lo->values, p.name);
      const double b = postfx::param_value(*method, hi->values, p.name);
      if (a == b) continue;  // not what the tiers change
      std::vector<double> values;
      for (const char* tier : {"low", "medium", "high"})
        if (const postfx::Preset* tp = postfx::find_tier(*method, tier))
          values.push_back(postfx::param_value(*method, tp->values, p.name));
      double twice = 2 * b;
      if (p.kind == postfx::ParamKind::OddInteger) twice = 2 * b + 1;
      if (twice <= p.max) values.push_back(twice);
      for (double v : values) {
        MethodSpec m = representative(*method);
        m.params[p.name] = v;
        m.name = method->name + "-" + p.name + std::to_string(static_cast<int>(v));
        add("linear/" + p.name + "/" + m.name + "/" + postfx::to_string(best) +
                "/1920x1080/threads:1",
            [m, best](benchmark::State& st) { bm_chain(st, m, best, 1, 1920, 1080); });
      }
    }
  }
  // The registry's order, for summarize.py's tables.
  std::string order;
  for (const postfx::MethodInfo* method : postfx::methods())
    for (const postfx::Preset& preset : method->presets)
      order += (order.empty() ? "" : ",") + preset.name;
  benchmark::AddCustomContext("preset_order", order);
}

// --dump_frame=DIR: writes the 1920x1080 input (colour, depth-derived CoC) and the output of
// each method at the best target as PFM (float, linear), for a look at what is measured.
void write_pfm(const std::string& path, const postfx::ConstRgbView& v) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "PF\n%d %d\n-1.0\n", v.width(), v.height());
  std::vector<float> row(static_cast<std::size_t>(v.width()) * 3);
  for (int y = v.height() - 1; y >= 0; --y) {  // PFM stores the bottom row first
    for (int x = 0; x < v.width(); ++x)
      for (int ch = 0; ch < 3; ++ch)
        row[static_cast<std::size_t>(x) * 3 + static_cast<std::size_t>(ch)] = v.c[ch].at(x, y);
    std::fwrite(row.data(), sizeof(float), row.size(), f);
  }
  std::fclose(f);
}

int dump_frames(const std::string& dir) {
  const int w = 1920, h = 1080;
  const Frame& f = frame(w, h);
  write_pfm(dir + "/input_color.pfm", f.color.view());
  bool first = true;
  for (const postfx::MethodInfo* method : postfx::methods()) {
    const MethodSpec m = representative(*method);
    DepthOfField dof(settings_for(m, postfx::best_target(), 2));
    postfx::RgbImage out(w, h);
    dof.apply(f.color.view(), f.depth.view(), out.view());
    write_pfm(dir + "/output_" + m.name + ".pfm", out.view());
    if (first) {  // CoC as grey: 0.5 in focus, 0 at -32 px, 1 at +32 px (the same for all)
      first = false;
      postfx::Plane full(w, h);
      postfx::coc_map(dof.settings().coc, f.depth.view(), full.view());
      postfx::RgbImage coc(w, h);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          for (int ch = 0; ch < 3; ++ch) coc.c[ch].at(x, y) = 0.5f + full.at(x, y) / 64.0f;
      write_pfm(dir + "/input_coc.pfm", coc.view());
    }
  }
  std::fprintf(stderr, "wrote %s/{input_color,input_coc,output_*}.pfm\n", dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  bool listing = false;  // --benchmark_list_tests: names only, no start-up measurements
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--dump_frame=", 0) == 0) return dump_frames(a.substr(13));
    if (a.rfind("--benchmark_list_tests", 0) == 0 && a.find("=false") == std::string::npos &&
        a.find("=0") == std::string::npos)
      listing = true;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!listing) print_header();
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

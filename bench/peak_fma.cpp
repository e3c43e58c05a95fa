// The peak-FMA loop, compiled per Highway target (static per-target functions picked by
// target bit at run time, the way postfx's simd_passes() picks its tables).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "peak_fma.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "peak_fma.h"

HWY_BEFORE_NAMESPACE();
namespace bench {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Enough independent chains to cover FMA latency x FMA ports (4 x 2 on current x86 cores)
// with room to spare, while every accumulator still fits a register: AVX-512 has 32
// vector registers, the others 16 (two stay free for the constants).
#if HWY_TARGET == HWY_AVX3
constexpr int kAcc = 24;
#else
constexpr int kAcc = 12;
#endif

int Accumulators() {
  return kAcc;
}
int Lanes() {
  return static_cast<int>(hn::Lanes(hn::ScalableTag<float>()));
}

double FmaLoop(std::int64_t rounds, float* sink) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  // acc = acc * m + a converges to a / (1 - m) = 1: no overflow, no denormals.
  const V m = hn::Set(d, 0.999f), a = hn::Set(d, 0.001f);
  // Every loop over k is unrolled fully so the array becomes kAcc registers (checked in
  // the disassembly: the round loop is kAcc vfmadd on registers, no loads or stores).
  V acc[kAcc];
#pragma GCC unroll 32
  for (int k = 0; k < kAcc; ++k) acc[k] = hn::Set(d, 1.0f + 0.01f * static_cast<float>(k));
  for (std::int64_t i = 0; i < rounds; ++i) {
#pragma GCC unroll 32
    for (int k = 0; k < kAcc; ++k) acc[k] = hn::MulAdd(acc[k], m, a);
  }
  V sum = acc[0];
#pragma GCC unroll 32
  for (int k = 1; k < kAcc; ++k) sum = sum + acc[k];
  *sink = hn::GetLane(hn::SumOfLanes(d, sum));
  return static_cast<double>(rounds) * kAcc * static_cast<double>(hn::Lanes(d)) * 2.0;
}

}  // namespace HWY_NAMESPACE
}  // namespace bench
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <hwy/targets.h>

namespace bench {
namespace {

struct Entry {
  double (*loop)(std::int64_t, float*);
  int (*lanes)();
  int (*accumulators)();
};

// postfx's plain C++ reference (Target::Scalar) runs one lane in the baseline ISA: its peak
// is this loop, compiled the same way (here, outside Highway's per-target code). The empty asm
// pins each accumulator to a register of its own, so the compiler can neither pack them into
// vectors nor keep them in memory (checked in the disassembly: 12 mulss + addss on registers).
constexpr int kScalarAcc = 12;

inline void scalar_step(float& acc, float m, float a) {
  acc = acc * m + a;
#if defined(__x86_64__) || defined(__i386__)
  asm volatile("" : "+x"(acc));
#elif defined(__aarch64__)
  asm volatile("" : "+w"(acc));
#endif
}

double scalar_loop(std::int64_t rounds, float* sink) {
  const float m = 0.999f, a = 0.001f;
  float a0 = 1.00f, a1 = 1.01f, a2 = 1.02f, a3 = 1.03f, a4 = 1.04f, a5 = 1.05f;
  float a6 = 1.06f, a7 = 1.07f, a8 = 1.08f, a9 = 1.09f, a10 = 1.10f, a11 = 1.11f;
  for (std::int64_t i = 0; i < rounds; ++i) {
    scalar_step(a0, m, a);
    scalar_step(a1, m, a);
    scalar_step(a2, m, a);
    scalar_step(a3, m, a);
    scalar_step(a4, m, a);
    scalar_step(a5, m, a);
    scalar_step(a6, m, a);
    scalar_step(a7, m, a);
    scalar_step(a8, m, a);
    scalar_step(a9, m, a);
    scalar_step(a10, m, a);
    scalar_step(a11, m, a);
  }
  *sink = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10 + a11;
  return static_cast<double>(rounds) * kScalarAcc * 2.0;
}
int scalar_lanes() {
  return 1;
}
int scalar_accumulators() {
  return kScalarAcc;
}

std::int64_t hwy_bit(postfx::Target t) {
  switch (t) {
    case postfx::Target::HwyScalar: return HWY_SCALAR;
    case postfx::Target::Sse4: return HWY_SSE4;
    case postfx::Target::Avx2: return HWY_AVX2;
    case postfx::Target::Avx512: return HWY_AVX3;
    default: return 0;
  }
}

const Entry* entry(postfx::Target t) {
  if (t == postfx::Target::Scalar) {
    static const Entry e{&scalar_loop, &scalar_lanes, &scalar_accumulators};
    return &e;
  }
  const std::int64_t bit = hwy_bit(t);
  if ((hwy::SupportedTargets() & bit) == 0) return nullptr;
#define BENCH_ENTRY(NS)                                              \
  static const Entry e{&NS::FmaLoop, &NS::Lanes, &NS::Accumulators}; \
  return &e
#if HWY_TARGETS & HWY_SCALAR
  if (bit == HWY_SCALAR) {
    BENCH_ENTRY(N_SCALAR);
  }
#endif
#if HWY_TARGETS & HWY_SSE4
  if (bit == HWY_SSE4) {
    BENCH_ENTRY(N_SSE4);
  }
#endif
#if HWY_TARGETS & HWY_AVX2
  if (bit == HWY_AVX2) {
    BENCH_ENTRY(N_AVX2);
  }
#endif
#if HWY_TARGETS & HWY_AVX3
  if (bit == HWY_AVX3) {
    BENCH_ENTRY(N_AVX3);
  }
#endif
#undef BENCH_ENTRY
  return nullptr;
}

}  // namespace

bool fma_available(postfx::Target t) {
  return entry(t) != nullptr;
}

double fma_loop(postfx::Target t, std::int64_t rounds, float* sink) {
  const Entry* e = entry(t);
  return e ? e->loop(rounds, sink) : 0.0;
}

int fma_lanes(postfx::Target t) {
  const Entry* e = entry(t);
  return e ? e->lanes() : 0;
}

int fma_accumulators(postfx::Target t) {
  const Entry* e = entry(t);
  return e ? e->accumulators() : 0;
}

}  // namespace bench
#endif  // HWY_ONCE

// Which compiled Highway table serves a requested target. Included by each SIMD file's
// HWY_ONCE part, after Highway has compiled that file once per target.
//
// postfx picks one table per DepthOfField, from the target its settings name, rather than
// calling through HWY_DYNAMIC_DISPATCH as engine/ does: a caller (the tests, the benchmarks,
// dof apply --target) may run any target this CPU supports, not only the best, to compare
// it with the scalar reference in the same process.
#pragma once

#include <hwy/highway.h>

#include <array>
#include <cstdint>

namespace postfx {

// Each Highway target postfx names (dof.h's Target), in the order of the tables below.
inline constexpr std::array<std::int64_t, 9> kSimdTargetBits = {
    HWY_SCALAR, HWY_SSE4, HWY_AVX2,    HWY_AVX3,    HWY_NEON,
    HWY_SVE,    HWY_SVE2, HWY_SVE_256, HWY_SVE2_128};

template <class Table>
const Table* pick_simd_table(std::int64_t target,
                             const std::array<const Table*, kSimdTargetBits.size()>& tables) {
  for (std::size_t i = 0; i < kSimdTargetBits.size(); ++i)
    if (target == kSimdTargetBits[i]) return tables[i];
  return nullptr;
}

}  // namespace postfx

// The tables' addresses, nullptr for a target this build did not compile (on x86 the Arm ones,
// on aarch64 the x86 ones and HWY_SCALAR, NEON being aarch64's baseline).
#if HWY_TARGETS & HWY_SCALAR
#define POSTFX_SIMD_TABLE_SCALAR(name) &N_SCALAR::name
#else
#define POSTFX_SIMD_TABLE_SCALAR(name) nullptr
#endif
#if HWY_TARGETS & HWY_SSE4
#define POSTFX_SIMD_TABLE_SSE4(name) &N_SSE4::name
#else
#define POSTFX_SIMD_TABLE_SSE4(name) nullptr
#endif
#if HWY_TARGETS & HWY_AVX2
#define POSTFX_SIMD_TABLE_AVX2(name) &N_AVX2::name
#else
#define POSTFX_SIMD_TABLE_AVX2(name) nullptr
#endif
#if HWY_TARGETS & HWY_AVX3
#define POSTFX_SIMD_TABLE_AVX3(name) &N_AVX3::name
#else
#define POSTFX_SIMD_TABLE_AVX3(name) nullptr
#endif
#if HWY_TARGETS & HWY_NEON
#define POSTFX_SIMD_TABLE_NEON(name) &N_NEON::name
#else
#define POSTFX_SIMD_TABLE_NEON(name) nullptr
#endif
#if HWY_TARGETS & HWY_SVE
#define POSTFX_SIMD_TABLE_SVE(name) &N_SVE::name
#else
#define POSTFX_SIMD_TABLE_SVE(name) nullptr
#endif
#if HWY_TARGETS & HWY_SVE2
#define POSTFX_SIMD_TABLE_SVE2(name) &N_SVE2::name
#else
#define POSTFX_SIMD_TABLE_SVE2(name) nullptr
#endif
#if HWY_TARGETS & HWY_SVE_256
#define POSTFX_SIMD_TABLE_SVE_256(name) &N_SVE_256::name
#else
#define POSTFX_SIMD_TABLE_SVE_256(name) nullptr
#endif
#if HWY_TARGETS & HWY_SVE2_128
#define POSTFX_SIMD_TABLE_SVE2_128(name) &N_SVE2_128::name
#else
#define POSTFX_SIMD_TABLE_SVE2_128(name) nullptr
#endif
#define POSTFX_SIMD_TABLES(name)                                                                 \
  {                                                                                              \
    POSTFX_SIMD_TABLE_SCALAR(name), POSTFX_SIMD_TABLE_SSE4(name), POSTFX_SIMD_TABLE_AVX2(name),  \
        POSTFX_SIMD_TABLE_AVX3(name), POSTFX_SIMD_TABLE_NEON(name), POSTFX_SIMD_TABLE_SVE(name), \
        POSTFX_SIMD_TABLE_SVE2(name), POSTFX_SIMD_TABLE_SVE_256(name),                           \
        POSTFX_SIMD_TABLE_SVE2_128(name)                                                         \
  }

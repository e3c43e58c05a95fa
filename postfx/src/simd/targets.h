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

template <class Table>
const Table* pick_simd_table(std::int64_t target, const std::array<const Table*, 4>& tables) {
  constexpr std::array<std::int64_t, 4> kBits = {HWY_SCALAR, HWY_SSE4, HWY_AVX2, HWY_AVX3};
  for (std::size_t i = 0; i < kBits.size(); ++i)
    if (target == kBits[i]) return tables[i];
  return nullptr;
}

}  // namespace postfx

// The four tables' addresses, nullptr for a target this build did not compile.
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
#define POSTFX_SIMD_TABLES(name)                                                                \
  {                                                                                             \
    POSTFX_SIMD_TABLE_SCALAR(name), POSTFX_SIMD_TABLE_SSE4(name), POSTFX_SIMD_TABLE_AVX2(name), \
        POSTFX_SIMD_TABLE_AVX3(name)                                                            \
  }

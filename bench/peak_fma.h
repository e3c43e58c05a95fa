// Peak floating-point rate of one core: a loop of independent fused multiply-adds kept in
// registers, compiled once per Highway target (the same targets postfx compiles).
#pragma once

#include <cstdint>

#include "postfx/dof.h"

namespace bench {

// Whether this build compiled the FMA loop for `t` and this CPU runs it. Target::Scalar
// (postfx's plain C++ reference) has a plain C++ one-lane loop of its own, compiled for the
// baseline ISA as the reference is (a multiply and an add where that ISA has no FMA).
bool fma_available(postfx::Target t);

// Runs `rounds` rounds of fma_accumulators(t) independent vector multiply-adds and returns
// the flops done (2 per lane per multiply-add); 0 when !fma_available(t). The result of
// the accumulators goes to *sink so nothing can be optimised away.
double fma_loop(postfx::Target t, std::int64_t rounds, float* sink);

int fma_lanes(postfx::Target t);         // float lanes per vector
int fma_accumulators(postfx::Target t);  // independent chains per round

}  // namespace bench

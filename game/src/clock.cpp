#include "game/clock.h"

#include <algorithm>
#include <stdexcept>

namespace game {

FixedStepClock::FixedStepClock(double step_s, int max_steps_per_frame)
    : step_s_(step_s), max_steps_(max_steps_per_frame) {
  if (!(step_s > 0) || max_steps_per_frame < 1)
    throw std::invalid_argument("FixedStepClock: step must be > 0 and max steps >= 1");
}

int FixedStepClock::advance(double elapsed_s) {
  banked_s_ += std::max(0.0, elapsed_s);
  // A hair of tolerance: 1/30 s banked must give exactly four 1/120 s steps despite rounding.
  const double tolerance = 1e-9;
  int steps = static_cast<int>((banked_s_ + tolerance) / step_s_);
  banked_s_ = std::max(0.0, banked_s_ - steps * step_s_);
  if (steps > max_steps_) {
    dropped_s_ += (steps - max_steps_) * step_s_;
    steps = max_steps_;
  }
  steps_ += steps;
  return steps;
}

}  // namespace game

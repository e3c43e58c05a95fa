// The game loop's clock: simulation in fixed steps, rendering as often as it can. Real (or
// scripted) elapsed time is banked and spent in whole steps, so the simulation is the same
// whatever the frame rate.
#pragma once

namespace game {

class FixedStepClock {
 public:
  // step_s: the simulation step; max_steps_per_frame bounds the catch-up after a stall, so
  // a slow frame cannot make the next one slower still (the excess time is dropped).
  explicit FixedStepClock(double step_s = 1.0 / 120.0, int max_steps_per_frame = 30);

  // Banks elapsed seconds and returns how many steps to simulate now.
  int advance(double elapsed_s);
  double step_s() const { return step_s_; }
  // Simulated seconds so far (whole steps).
  double sim_time_s() const { return static_cast<double>(steps_) * step_s_; }
  long long steps() const { return steps_; }
  // Seconds dropped because a frame needed more than max_steps_per_frame.
  double dropped_s() const { return dropped_s_; }

 private:
  double step_s_;
  int max_steps_;
  double banked_s_ = 0;
  double dropped_s_ = 0;
  long long steps_ = 0;
};

}  // namespace game

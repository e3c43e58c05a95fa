// The game sample without a window: focus pull, crosshair probe, input mapping (keys, mouse and
// gamepad), aim down sights, the fixed-step clock, collision, scripts, the iron sights in the
// frame, and headless scripted runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <vector>

#include <hwy/highway.h>

#include "base/srgb.h"
#include "engine/scene.h"
#include "game/clock.h"
#include "game/collision.h"
#include "game/display_encode.h"
#include "game/focus.h"
#include "game/game.h"
#include "game/headless.h"
#include "game/input.h"
#include "game/player.h"
#include "game/script.h"

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kDt = 1.0f / 120.0f;

// --- focus pull -------------------------------------------------------------------------

struct PullRun {
  float at_pull_time_m = 0;  // distance when pull_time has passed
  float overshoot_d = 0;     // furthest past the target, dioptres (0: never past)
  float early_m = 0;         // distance at a quarter of the pull time
};

PullRun run_pull(float from_m, float to_m, float pull_s) {
  game::FocusPull pull(pull_s, from_m);
  PullRun r;
  const float sign = (1 / to_m > 1 / from_m) ? 1.0f : -1.0f;  // direction of travel in dioptres
  const int steps = static_cast<int>(std::lround(pull_s / kDt));
  for (int i = 1; i <= 3 * steps; ++i) {
    pull.update(to_m, kDt);
    const float past = sign * (1 / pull.distance_m() - 1 / to_m);
    r.overshoot_d = std::max(r.overshoot_d, past);
    if (i == steps / 4) r.early_m = pull.distance_m();
    if (i == steps) r.at_pull_time_m = pull.distance_m();
  }
  return r;
}

float residual(float from_m, float to_m, float now_m) {
  return std::abs(1 / now_m - 1 / to_m) / std::abs(1 / from_m - 1 / to_m);
}

TEST(FocusPull, ConvergesWithinThePullTimeWithoutOvershoot) {
  // The stated bound: after pull_time the error is at most 1 % of the step (in dioptres),
  // and the focus never passes a still target (overshoot 0).
  const struct {
    float from, to, pull;
  } cases[] = {{2, 10, 0.3f}, {10, 2, 0.3f}, {3.5f, 200, 0.35f}, {200, 0.8f, 0.5f}, {8, 4, 1.0f}};
  for (const auto& c : cases) {
    const PullRun r = run_pull(c.from, c.to, c.pull);
    EXPECT_LE(residual(c.from, c.to, r.at_pull_time_m),
              game::FocusPull::kResidualAtPullTime + 1e-3f)
        << c.from << " -> " << c.to;
    EXPECT_LE(r.overshoot_d, 1e-6f) << c.from << " -> " << c.to;
    // Smooth, not a jump: a quarter of the way through, well short of the target.
    EXPECT_GT(residual(c.from, c.to, r.early_m), 0.25f) << c.from << " -> " << c.to;
  }
}

TEST(FocusPull, RetargetMidPullNeverPassesTheNewTarget) {
  // Pulling from 20 m towards 1 m, the crosshair moves to a wall at 5 m a few steps in: the
  // focus is then still beyond 5 m and moving fast towards 1 m. Without a stop the spring's
  // carried speed would take it past 5 m (by 26 % of the remaining step, two steps in).
  for (int steps_before : {1, 2, 3}) {
    game::FocusPull pull(0.3f, 20.0f);
    for (int i = 0; i < steps_before; ++i) pull.update(1.0f, kDt);
    ASSERT_GT(pull.distance_m(), 5.0f);
    float nearest = pull.distance_m();
    for (int i = 0; i < 120; ++i) {
      pull.update(5.0f, kDt);
      nearest = std::min(nearest, pull.distance_m());
    }
    EXPECT_GE(nearest, 5.0f - 1e-4f) << steps_before;
    EXPECT_NEAR(pull.distance_m(), 5.0f, 1e-3f);
  }
  // Pulled back the other way mid-pull (speed away from the new target): converges too.
  game::FocusPull back(0.3f, 20.0f);
  for (int i = 0; i < 18; ++i) back.update(2.0f, kDt);
  for (int i = 0; i < 60; ++i) back.update(8.0f, kDt);
  EXPECT_NEAR(back.distance_m(), 8.0f, 0.1f);
}

// --- display encode -----------------------------------------------------------------------

// Every SIMD target this CPU runs gives encode_srgb8's bytes, the exact curve's code at the
// anchors, and turns what is not a colour (NaN, negative, infinite) into black or white.
TEST(DisplayEncode, SimdRowsMatchTheScalarTableOnEveryTarget) {
  std::vector<float> r, g, b;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float specials[] = {0.0f, -0.0f, 1.0f, 0.5f, -1.0f, nan, inf, -inf, 1e-8f, 2.0f};
  for (float v : specials) r.push_back(v);
  // Values on and beside every third table step's rounding boundary, where rounding instead
  // of truncating the index would pick the neighbouring entry.
  for (int i = 0; i < game::kDisplayLutSize; i += 3) {
    const float edge = (static_cast<float>(i) + 0.5f) / game::kDisplayLutSize;
    r.push_back(std::nextafter(edge, 0.0f));
    r.push_back(edge);
    r.push_back(std::nextafter(edge, 2.0f));
  }
  r.push_back(0.25f);  // an odd length: the row's tail takes the scalar path
  for (std::size_t i = 0; i < r.size(); ++i) {
    g.push_back(r[(i * 7 + 3) % r.size()]);
    b.push_back(r[(i * 13 + 5) % r.size()]);
  }
  const int n = static_cast<int>(r.size());
  ASSERT_NE(n % 16, 0);
  const std::uint32_t* lut = game::display_lut().data();
  for (const float scale : {1.0f, 0.75f, 4.0f}) {
    std::vector<std::uint8_t> want(static_cast<std::size_t>(n) * 4);
    for (int x = 0; x < n; ++x) {
      want[4 * x + 0] = game::encode_srgb8(lut, r[x], scale);
      want[4 * x + 1] = game::encode_srgb8(lut, g[x], scale);
      want[4 * x + 2] = game::encode_srgb8(lut, b[x], scale);
      want[4 * x + 3] = 255;
    }
    const std::int64_t compiled = HWY_SCALAR | HWY_SSE4 | HWY_AVX2 | HWY_AVX3;
    for (std::int64_t t = compiled & hwy::SupportedTargets(); t != 0; t &= t - 1) {
      const std::int64_t target = t & -t;
      hwy::SetSupportedTargetsForTest(target);
      std::vector<std::uint8_t> got(want.size(), 7);
      game::encode_rgba8_row(r.data(), g.data(), b.data(), n, scale, got.data());
      hwy::SetSupportedTargetsForTest(0);
      EXPECT_EQ(got, want) << hwy::TargetName(target) << " scale " << scale;
    }
  }
  // The anchors: the table's codes are the sRGB curve's, rounded.
  EXPECT_EQ(game::encode_srgb8(lut, 0.0f, 1), 0);
  EXPECT_EQ(game::encode_srgb8(lut, 1.0f, 1), 255);
  EXPECT_EQ(game::encode_srgb8(lut, 0.5f, 1), std::lround(255 * base::linear_to_srgb(0.5)));
  EXPECT_EQ(game::encode_srgb8(lut, 0.25f, 2), game::encode_srgb8(lut, 0.5f, 1));
  EXPECT_EQ(game::encode_srgb8(lut, nan, 1), 0);
  EXPECT_EQ(game::encode_srgb8(lut, inf, 1), 255);
}

// --- crosshair probe --------------------------------------------------------------------

struct DepthImage {
  int w = 64, h = 48;
  std::vector<float> d = std::vector<float>(64 * 48, 10.0f);
  float& at(int x, int y) { return d[static_cast<std::size_t>(y * w + x)]; }
  float probe(const game::ProbeSettings& s) {
    return game::probe_focus_depth(d.data(), w, h, w, w / 2, h / 2, s);
  }
};

TEST(Probe, SkyGivesFarFocus) {
  DepthImage img;
  std::fill(img.d.begin(), img.d.end(), kInf);
  game::ProbeSettings s;
  s.far_focus_m = 150;
  EXPECT_FLOAT_EQ(img.probe(s), 150.0f);
  // A little of the wall at the square's edge does not pull focus off the sky...
  for (int y = 0; y < img.h; ++y) img.at(img.w / 2 + 6, y) = 4.0f;
  EXPECT_FLOAT_EQ(img.probe(s), 150.0f);
}

TEST(Probe, ThinObjectUnderTheCrosshairWins) {
  DepthImage img;  // background at 10 m
  game::ProbeSettings s;
  s.radius_px = 6;  // 13 x 13 square
  // A pole 5 px wide (5/13 of the square) at 2 m through the crosshair.
  for (int y = 0; y < img.h; ++y)
    for (int x = img.w / 2 - 2; x <= img.w / 2 + 2; ++x) img.at(x, y) = 2.0f;
  EXPECT_FLOAT_EQ(img.probe(s), 2.0f);
}

TEST(Probe, OneStrayPixelDoesNot) {
  DepthImage img;
  img.at(img.w / 2, img.h / 2) = 0.5f;  // a speck (an edge pixel, a leaf)
  EXPECT_FLOAT_EQ(img.probe({}), 10.0f);
  // And the result stays within the focus range.
  std::fill(img.d.begin(), img.d.end(), 0.01f);
  game::ProbeSettings s;
  EXPECT_FLOAT_EQ(img.probe(s), s.min_focus_m);
}

// --- input mapping ----------------------------------------------------------------------

TEST(Input, MovementKeysMapToANormalisedMoveVector) {
  game::InputState in;
  game::Bindings b;
  in.press(game::Key::W);
  in.press(game::Key::D);
  game::Actions a = game::map_input(in, b, kDt);
  EXPECT_NEAR(a.move.x, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(a.move.y, std::sqrt(0.5f), 1e-6f);
  in.press(game::Key::S);  // forward and back cancel
  a = game::map_input(in, b, kDt);
  EXPECT_FLOAT_EQ(a.move.y, 0.0f);
  EXPECT_FLOAT_EQ(a.move.x, 1.0f);
  in.press(game::Key::Shift);
  in.press(game::Key::MouseRight);
  a = game::map_input(in, b, kDt);
  EXPECT_TRUE(a.sprint);
  EXPECT_EQ(a.aim, 1.0f);
}

TEST(Input, TogglesFireOnceAndHeldKeysStay) {
  game::InputState in;
  game::Bindings b;
  in.press(game::Key::F1);
  in.press(game::Key::F);
  EXPECT_TRUE(game::map_input(in, b, kDt).toggle_ui);
  EXPECT_TRUE(game::map_input(in, b, kDt).toggle_fly);
  in.consume();
  in.press(game::Key::F1);  // still held: a repeat is not a new press
  EXPECT_FALSE(game::map_input(in, b, kDt).toggle_ui);
  EXPECT_TRUE(in.down(game::Key::F1));
  in.release(game::Key::F1);
  in.press(game::Key::F1);
  EXPECT_TRUE(game::map_input(in, b, kDt).toggle_ui);
}

TEST(Input, MouseLooksAndWheelFocuses) {
  game::InputState in;
  game::Bindings b;
  b.look_deg_per_px = 0.1f;
  in.add_mouse({50, 20});  // right and down
  in.add_scroll(2);
  game::Actions a = game::map_input(in, b, kDt);
  EXPECT_FLOAT_EQ(a.look_deg.x, 5.0f);
  EXPECT_FLOAT_EQ(a.look_deg.y, -2.0f);  // down on screen looks down
  EXPECT_FLOAT_EQ(a.focus_notches, 2.0f);
  b.invert_y = true;
  EXPECT_FLOAT_EQ(game::map_input(in, b, kDt).look_deg.y, 2.0f);
  in.consume();
  a = game::map_input(in, b, kDt);
  EXPECT_FLOAT_EQ(a.look_deg.x, 0.0f);
  EXPECT_FLOAT_EQ(a.focus_notches, 0.0f);
  // Rebinding moves the action.
  b.aim = game::Key::MouseLeft;
  in.press(game::Key::MouseRight);
  EXPECT_EQ(game::map_input(in, b, kDt).aim, 0.0f);
  EXPECT_EQ(game::key_from_name("mouse_right"), game::Key::MouseRight);
  EXPECT_FALSE(game::key_from_name("hyperspace").has_value());
}

// --- gamepad ----------------------------------------------------------------------------

TEST(Gamepad, SticksInsideTheDeadZoneDoNothing) {
  game::InputState in;
  const game::Bindings b;
  const float dz = b.pad.dead_zone;
  // A stick at rest drifts a little, in any direction: inside the radius, nothing.
  for (const glm::vec2 drift : {glm::vec2(0.9f * dz, 0), glm::vec2(0, -0.9f * dz),
                                glm::vec2(0.6f * dz, 0.6f * dz), glm::vec2(-0.05f, 0.07f)}) {
    in.set_axis(game::Axis::LeftX, drift.x);
    in.set_axis(game::Axis::LeftY, drift.y);
    in.set_axis(game::Axis::RightX, drift.x);
    in.set_axis(game::Axis::RightY, drift.y);
    const game::Actions a = game::map_input(in, b, kDt);
    EXPECT_EQ(a.move, glm::vec2(0.0f)) << drift.x << ", " << drift.y;
    EXPECT_EQ(a.look_deg, glm::vec2(0.0f)) << drift.x << ", " << drift.y;
  }
  // Just past it, a little; a trigger resting near 0 is not aiming.
  in.set_axis(game::Axis::RightX, 1.1f * dz);
  in.set_axis(game::Axis::RightY, 0);
  in.set_axis(game::Axis::LeftTrigger, 0.5f * b.pad.trigger_dead_zone);
  const game::Actions a = game::map_input(in, b, kDt);
  EXPECT_GT(a.look_deg.x, 0.0f);
  EXPECT_LT(a.look_deg.x, 0.001f * b.pad.look_deg_per_s * kDt);
  EXPECT_EQ(a.aim, 0.0f);
}

TEST(Gamepad, LookFollowsTheResponseCurve) {
  game::Bindings b;
  b.pad.dead_zone = 0.2f;
  b.pad.look_exponent = 2;
  b.pad.look_deg_per_s = 100;
  // Half the travel past the dead zone gives a quarter of the speed (squared); the rim, all.
  const struct {
    float raw, speed;
  } cases[] = {{0.2f, 0}, {0.6f, 0.25f}, {0.8f, 0.5625f}, {1.0f, 1}};
  for (const auto& c : cases) {
    EXPECT_NEAR(glm::length(game::stick_response({c.raw, 0}, 0.2f, 2)), c.speed, 1e-6f) << c.raw;
    game::InputState in;
    in.set_axis(game::Axis::RightX, c.raw);
    EXPECT_NEAR(game::map_input(in, b, kDt).look_deg.x, c.speed * 100 * kDt, 1e-6f) << c.raw;
  }
  // Radial: a diagonal keeps its direction, and the rim is the rim in every direction.
  const glm::vec2 d = game::stick_response({0.5f, -0.5f}, 0.2f, 2);
  EXPECT_NEAR(d.x, -d.y, 1e-6f);
  EXPECT_NEAR(glm::length(game::stick_response({0.7071f, 0.7071f}, 0.2f, 2)), 1.0f, 1e-3f);
  // Stick up (y = -1) looks up, as the mouse moved up does; inverted, down.
  game::InputState in;
  in.set_axis(game::Axis::RightY, -1);
  EXPECT_NEAR(game::map_input(in, b, kDt).look_deg.y, 100 * kDt, 1e-6f);
  b.invert_y = true;
  EXPECT_NEAR(game::map_input(in, b, kDt).look_deg.y, -100 * kDt, 1e-6f);
  // The left stick moves, linearly past the dead zone, and adds to the keys up to length 1.
  in = {};
  in.set_axis(game::Axis::LeftY, -0.6f);
  EXPECT_NEAR(game::map_input(in, b, kDt).move.y, 0.5f, 1e-6f);
  in.set_axis(game::Axis::LeftY, -1);
  in.press(game::Key::D);
  const glm::vec2 move = game::map_input(in, b, kDt).move;
  EXPECT_NEAR(glm::length(move), 1.0f, 1e-6f);
  EXPECT_NEAR(move.x, move.y, 1e-6f);
}

TEST(Gamepad, HalfTriggerGivesTheHalfWayZoomAndAperture) {
  game::AimTuning t;  // 60 degrees, zoom 2, f/8 to f/1.4
  game::InputState in;
  in.set_axis(game::Axis::LeftTrigger, 0.5f);
  const game::Actions a = game::map_input(in, game::Bindings{}, kDt);
  EXPECT_FLOAT_EQ(a.aim, 0.5f);
  game::AimDownSights ads(t, 0.3f, 6.0f);
  for (int i = 0; i < 120; ++i) ads.step(a.aim, 2.5f, 0, kDt);
  EXPECT_FLOAT_EQ(ads.blend(), 0.5f);  // the sights stop half way up
  EXPECT_TRUE(ads.aiming());           // and the focus follows the crosshair
  EXPECT_NEAR(ads.focus_m(), 2.5f, 0.01f);
  // Half way: tan(fov / 2) shrunk by 1.5 (of 2), the aperture half way in stops.
  const float hip = t.hip_fov_y_deg * 3.14159265f / 180;
  EXPECT_NEAR(std::tan(ads.fov_y_rad() / 2), std::tan(hip / 2) / 1.5f, 1e-5f);
  EXPECT_NEAR(ads.f_number(), std::sqrt(t.hip_f_number * t.aim_f_number), 1e-4f);
  // Pulled the rest of the way: fully aimed; let go: back to the hip.
  for (int i = 0; i < 120; ++i) ads.step(1.0f, 2.5f, 0, kDt);
  EXPECT_NEAR(ads.f_number(), t.aim_f_number, 1e-4f);
  for (int i = 0; i < 120; ++i) ads.step(0.0f, 2.5f, 0, kDt);
  EXPECT_FLOAT_EQ(ads.blend(), 0.0f);
  EXPECT_FALSE(ads.aiming());
}

TEST(Gamepad, RightBumperIsTheManualFocusWheel) {
  // Held, the bumper turns the right stick into the wheel: a second at the rim is
  // focus_notches_per_s notches, as that many wheel notches would be; the view does not turn.
  const game::Bindings b;
  game::InputState in;
  in.press(game::Key::PadRightBumper);
  in.set_axis(game::Axis::RightY, -1);  // up: nearer, as the wheel up
  in.set_axis(game::Axis::RightX, 0.3f);
  const game::Actions a = game::map_input(in, b, kDt);
  EXPECT_EQ(a.look_deg, glm::vec2(0.0f));
  EXPECT_NEAR(a.focus_notches, b.pad.focus_notches_per_s * kDt, 1e-6f);
  game::AimDownSights pad({}, 0.3f, 8.0f), wheel({}, 0.3f, 8.0f);
  for (int i = 0; i < 120; ++i) pad.step(0, 8.0f, game::map_input(in, b, kDt).focus_notches, kDt);
  game::InputState scrolled;
  scrolled.add_scroll(b.pad.focus_notches_per_s);
  wheel.step(0, 8.0f, game::map_input(scrolled, b, kDt).focus_notches, kDt);
  EXPECT_NEAR(pad.manual_focus_m(), wheel.manual_focus_m(), 1e-3f);
  EXPECT_NEAR(pad.manual_focus_m(), 8.0f * std::exp2(-8 * 0.25f), 1e-3f);  // 2 stops: 2 m
  // Let go of the bumper: the stick looks again.
  in.release(game::Key::PadRightBumper);
  EXPECT_GT(game::map_input(in, b, kDt).look_deg.y, 0.0f);
  EXPECT_EQ(game::map_input(in, b, kDt).focus_notches, 0.0f);
}

TEST(Gamepad, ButtonsDoWhatTheKeysDo) {
  const game::Bindings b;
  using K = game::Key;
  auto mapped = [&](K key) {
    game::InputState in;
    in.press(key);
    return game::map_input(in, b, kDt);
  };
  const std::pair<K, K> same[] = {
      {K::Space, K::PadA}, {K::Ctrl, K::PadB},   {K::Shift, K::PadLeftStick},
      {K::F, K::PadY},     {K::M, K::PadX},      {K::V, K::PadUp},
      {K::G, K::PadRight}, {K::F1, K::PadStart}, {K::F12, K::PadBack}};
  for (const auto& [key, button] : same) {
    const game::Actions k = mapped(key), p = mapped(button);
    EXPECT_EQ(p.vertical, k.vertical) << game::key_name(button);
    EXPECT_EQ(p.jump, k.jump) << game::key_name(button);
    EXPECT_EQ(p.sprint, k.sprint) << game::key_name(button);
    EXPECT_EQ(p.toggle_fly, k.toggle_fly) << game::key_name(button);
    EXPECT_EQ(p.next_method, k.next_method) << game::key_name(button);
    EXPECT_EQ(p.next_view, k.next_view) << game::key_name(button);
    EXPECT_EQ(p.toggle_path, k.toggle_path) << game::key_name(button);
    EXPECT_EQ(p.toggle_ui, k.toggle_ui) << game::key_name(button);
    EXPECT_EQ(p.screenshot, k.screenshot) << game::key_name(button);
  }
  EXPECT_TRUE(mapped(K::PadA).jump);
  EXPECT_EQ(mapped(K::PadB).vertical, -1.0f);
  EXPECT_TRUE(mapped(K::PadBack).screenshot);
  // Axis values out of range or not numbers are held to the range.
  game::InputState in;
  in.set_axis(game::Axis::LeftTrigger, -1);
  EXPECT_EQ(in.axis(game::Axis::LeftTrigger), 0.0f);
  in.set_axis(game::Axis::LeftX, 3);
  EXPECT_EQ(in.axis(game::Axis::LeftX), 1.0f);
  in.set_axis(game::Axis::LeftY, std::nanf(""));
  EXPECT_EQ(in.axis(game::Axis::LeftY), 0.0f);
  EXPECT_EQ(game::key_from_name("pad_rb"), K::PadRightBumper);
  EXPECT_EQ(game::axis_from_name("left_trigger"), game::Axis::LeftTrigger);
  EXPECT_FALSE(game::axis_from_name("throttle").has_value());
}

// --- aim down sights --------------------------------------------------------------------

TEST(AimDownSights, NarrowsOpensFocusesAndReturns) {
  game::AimTuning t;
  t.hip_fov_y_deg = 60;
  t.zoom = 2;
  t.transition_s = 0.2f;
  t.hip_f_number = 8;
  t.aim_f_number = 1.4f;
  game::AimDownSights ads(t, 0.3f, 6.0f);
  const float hip_fov = ads.fov_y_rad();
  EXPECT_NEAR(hip_fov, 60.0f * 3.14159265f / 180, 1e-5f);
  for (int i = 0; i < 120; ++i) ads.step(true, 2.5f, 0, kDt);  // one second aimed at 2.5 m
  EXPECT_FLOAT_EQ(ads.blend(), 1.0f);
  EXPECT_NEAR(std::tan(ads.fov_y_rad() / 2), std::tan(hip_fov / 2) / 2, 1e-5f);
  EXPECT_NEAR(ads.f_number(), 1.4f, 1e-4f);
  EXPECT_NEAR(ads.focus_m(), 2.5f, 0.01f);
  EXPECT_LT(ads.look_scale(), 1.0f);
  ads.step(true, 2.5f, 5, kDt);  // the wheel does nothing while aiming
  EXPECT_FLOAT_EQ(ads.manual_focus_m(), 6.0f);
  for (int i = 0; i < 120; ++i) ads.step(false, 2.5f, 0, kDt);
  EXPECT_FLOAT_EQ(ads.blend(), 0.0f);
  EXPECT_NEAR(ads.fov_y_rad(), hip_fov, 1e-6f);
  EXPECT_NEAR(ads.f_number(), 8.0f, 1e-4f);
  EXPECT_NEAR(ads.focus_m(), 6.0f, 0.02f);
  ads.step(false, 2.5f, 4, kDt);  // 4 notches of a quarter stop: half the distance
  EXPECT_NEAR(ads.manual_focus_m(), 3.0f, 1e-4f);
}

TEST(Lens, FocalLengthAndFieldOfViewAreInverse) {
  const float fov = game::fov_y_rad_of(50, 36, 16.0f / 9);
  EXPECT_NEAR(game::focal_length_mm(fov, 36, 16.0f / 9), 50, 1e-3f);
  EXPECT_NEAR(game::focal_length_mm(2 * std::atan(0.5f * 36 / 1.5f / 50), 36, 1.5f), 50, 1e-3f);
}

// --- clock ------------------------------------------------------------------------------

TEST(Clock, FixedStepsWhateverTheFrameRate) {
  game::FixedStepClock clock(1.0 / 120, 12);
  int total = 0;
  for (int i = 0; i < 30; ++i) total += clock.advance(1.0 / 30);
  EXPECT_EQ(total, 120);  // a second at 30 fps is 120 steps exactly
  game::FixedStepClock fast(1.0 / 120, 12);
  total = 0;
  for (int i = 0; i < 300; ++i) total += fast.advance(1.0 / 300);
  EXPECT_EQ(total, 120);
  EXPECT_EQ(fast.advance(2.0), 12);  // a stall is capped
  EXPECT_NEAR(fast.dropped_s(), 2.0 - 12.0 / 120, 1e-9);
}

// --- collision --------------------------------------------------------------------------

// A closed box room 10 x 4 x 10 m around the origin, floor at y = 0, as triangles.
std::vector<game::Triangle> box_room() {
  std::vector<game::Triangle> t;
  auto quad = [&](glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    t.push_back({a, b, c});
    t.push_back({a, c, d});
  };
  const float s = 5, h = 4;
  quad({-s, 0, -s}, {s, 0, -s}, {s, 0, s}, {-s, 0, s});
  quad({-s, h, -s}, {-s, h, s}, {s, h, s}, {s, h, -s});
  quad({-s, 0, -s}, {-s, h, -s}, {s, h, -s}, {s, 0, -s});
  quad({-s, 0, s}, {s, 0, s}, {s, h, s}, {-s, h, s});
  quad({-s, 0, -s}, {-s, 0, s}, {-s, h, s}, {-s, h, -s});
  quad({s, 0, -s}, {s, h, -s}, {s, h, s}, {s, 0, s});
  return t;
}

TEST(Collision, ClosestPointOnTriangle) {
  const game::Triangle t{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const glm::vec3 face = game::closest_point_on_triangle({0.2f, 0.2f, 3}, t);
  EXPECT_NEAR(face.x, 0.2f, 1e-6f);
  EXPECT_NEAR(face.y, 0.2f, 1e-6f);
  EXPECT_EQ(face.z, 0.0f);
  EXPECT_EQ(game::closest_point_on_triangle({-1, -1, 0}, t), glm::vec3(0, 0, 0));
  EXPECT_EQ(game::closest_point_on_triangle({0.5f, -2, 0}, t), glm::vec3(0.5f, 0, 0));
  const glm::vec3 q = game::closest_point_on_triangle({1, 1, 0}, t);
  EXPECT_NEAR(q.x, 0.5f, 1e-6f);
  EXPECT_NEAR(q.y, 0.5f, 1e-6f);
}

TEST(Collision, WalkingIntoAWallStopsAtIt) {
  const game::CollisionWorld world(box_room());
  game::Player p({0, 1.65f, 0}, {1, 0, 0});  // facing +X, the wall at x = 5
  game::Actions a;
  a.move = {0, 1};
  a.sprint = true;
  for (int i = 0; i < 5 * 120; ++i) p.step(a, kDt, world);
  const float r = p.tuning().radius;
  EXPECT_LE(p.eye().x, 5 - r + 1e-3f);
  EXPECT_GT(p.eye().x, 5 - r - 0.05f);  // it did get there
  EXPECT_TRUE(p.grounded());
  EXPECT_NEAR(p.eye().y, p.tuning().eye_height, 0.01f);  // standing on the floor
  // Into the corner, diagonally: out of both walls.
  a.move = {1, 1};
  for (int i = 0; i < 3 * 120; ++i) p.step(a, kDt, world);
  EXPECT_LE(p.eye().x, 5 - r + 1e-3f);
  EXPECT_LE(p.eye().z, 5 - r + 1e-3f);
  // Flying up stops at the ceiling.
  p.set_flying(true);
  a = {};
  a.vertical = 1;
  for (int i = 0; i < 3 * 120; ++i) p.step(a, kDt, world);
  EXPECT_LE(p.eye().y + r, 4.0f + 1e-3f);
}

TEST(Collision, FallingLandsOnTheFloor) {
  const game::CollisionWorld world(box_room());
  game::Player p({0, 3.5f, 0}, {0, 0, -1});
  for (int i = 0; i < 2 * 120; ++i) p.step({}, kDt, world);
  EXPECT_TRUE(p.grounded());
  EXPECT_NEAR(p.eye().y, p.tuning().eye_height, 0.01f);
}

const std::string kScenes = BOKEH_SCENE_DIR;

TEST(Collision, AtriumEndWallHolds) {
  const engine::Scene scene = engine::load_gltf(kScenes + "/atrium.glb");
  const game::CollisionWorld world(scene);
  game::Player p({-12, 1.7f, 0.6f}, {-1, 0, 0});  // west, towards the end wall at x = -15.5
  game::Actions a;
  a.move = {0, 1};
  a.sprint = true;
  for (int i = 0; i < 3 * 120; ++i) p.step(a, kDt, world);
  EXPECT_GE(p.eye().x, -15.5f + p.tuning().radius - 1e-3f);
  EXPECT_LT(p.eye().x, -15.0f);  // reached the wall rather than stopping short
  EXPECT_TRUE(p.grounded());
  EXPECT_NEAR(p.eye().y - p.tuning().eye_height, 0.0f, 0.02f);  // on the courtyard floor
}

// --- scripts ----------------------------------------------------------------------------

TEST(Script, ParsesPosesEventsAndSettings) {
  const game::Script s = game::parse_script(
      "fps 24\n# comment\nset pull_time 0.5\nat 1 press mouse_right   # aim\n"
      "at 0 pose 1 2 3 yaw 90 pitch -10\nat 2 pose 1 2 5 look 1 2 10\nat 1.5 scroll -2\n"
      "at 0.5 mouse 10 -5\n",
      "t.txt");
  EXPECT_DOUBLE_EQ(s.fps, 24);
  EXPECT_DOUBLE_EQ(s.duration_s, 2.5);
  ASSERT_EQ(s.poses.size(), 2u);
  EXPECT_NEAR(s.poses[1].yaw_deg, 180.0f, 1e-4f);  // looking down +Z
  ASSERT_EQ(s.events.size(), 3u);
  EXPECT_EQ(s.events[0].type, game::ScriptEvent::Type::Mouse);  // sorted by time
  EXPECT_EQ(s.events[1].key, game::Key::MouseRight);
  game::ScriptPose mid;
  ASSERT_TRUE(game::script_pose_at(s, 1.0, mid));
  EXPECT_NEAR(mid.eye.z, 4.0f, 1e-5f);
  EXPECT_NEAR(mid.yaw_deg, 135.0f, 1e-3f);
  EXPECT_FALSE(game::script_pose_at(s, 2.1, mid));
  game::GameSettings gs;
  game::apply_script_settings(s, gs);
  EXPECT_FLOAT_EQ(gs.pull_time_s, 0.5f);
}

TEST(Script, BadScriptsSayWhereAndWhat) {
  auto message = [](const std::string& text) {
    try {
      game::parse_script(text, "bad.txt");
    } catch (const game::ScriptError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("fps 30\nat 1 press hyperspace\n")
                .rfind("bad.txt:2: unknown key 'hyperspace' (w a s d", 0),
            0u);
  EXPECT_EQ(message("at 1 axis left_trigger 2\n"), "bad.txt:1: left_trigger must be 0..1");
  EXPECT_EQ(message("at 1 axis left_y -1.5\n"), "bad.txt:1: left_y must be -1..1");
  EXPECT_EQ(message("at 1 axis throttle 1\n").rfind("bad.txt:1: unknown axis 'throttle'", 0), 0u);
  EXPECT_EQ(message("at 1 axis left_x\n"), "bad.txt:1: missing axis value");
  EXPECT_EQ(message("at x press w\n"), "bad.txt:1: time must be a number, not 'x'");
  EXPECT_EQ(message("at 1 pose 1 2\n"), "bad.txt:1: missing eye coordinate");
  EXPECT_EQ(message("jump 3\n"), "bad.txt:1: unknown command 'jump' (fps, duration, set or at)");
  EXPECT_EQ(message("at 1 press w extra\n"),
            "bad.txt:1: unexpected 'extra' at the end of the line");
  EXPECT_EQ(message("duration 1\nat 2 press w\n").rfind("bad.txt: an event at 2", 0), 0u);
  EXPECT_EQ(message(""), "bad.txt: the script is empty (no poses, events or duration)");
  EXPECT_THROW(game::load_script("/nonexistent/script.txt"), game::ScriptError);
  game::GameSettings gs;
  EXPECT_THROW(game::apply_script_settings(game::parse_script("set warp 3\nduration 1\n", "s"), gs),
               game::ScriptError);
}

TEST(Script, EventsReachTheInputInTheirStep) {
  const game::Script s =
      game::parse_script("at 0.1 press w\nat 0.2 release w\nat 0.2 screenshot\n", "s");
  game::ScriptPlayer player(s);
  game::InputState in;
  EXPECT_EQ(player.feed(0.1, in), 0);
  EXPECT_FALSE(in.down(game::Key::W));
  player.feed(0.15, in);
  EXPECT_TRUE(in.down(game::Key::W));
  EXPECT_EQ(player.feed(0.25, in), 1);
  EXPECT_FALSE(in.down(game::Key::W));
  // Gamepad buttons and axes: an axis holds its value until set again.
  const game::Script pad = game::parse_script(
      "at 0.1 press pad_rb\nat 0.1 axis right_y -0.5\nat 0.3 axis left_trigger 0.75\n"
      "at 0.4 axis right_y 0\nat 0.4 release pad_rb\n",
      "pad");
  game::ScriptPlayer pad_player(pad);
  game::InputState pin;
  pad_player.feed(0.2, pin);
  EXPECT_TRUE(pin.down(game::Key::PadRightBumper));
  EXPECT_EQ(pin.axis(game::Axis::RightY), -0.5f);
  pin.consume();
  EXPECT_EQ(pin.axis(game::Axis::RightY), -0.5f);
  pad_player.feed(0.35, pin);
  EXPECT_EQ(pin.axis(game::Axis::LeftTrigger), 0.75f);
  pad_player.feed(0.5, pin);
  EXPECT_EQ(pin.axis(game::Axis::RightY), 0.0f);
  EXPECT_FALSE(pin.down(game::Key::PadRightBumper));
}

// --- the lens changes every frame ------------------------------------------------------

// The game's quality is the registry's tier presets; a method switch keeps the tier.
// The lens's aperture shape reaches the methods that draw it; the others get the round
// aperture, so the player may switch methods (M) under a shaped lens. A script sets it.
TEST(DofChoice, ApertureShapeReachesOnlyTheMethodsThatDrawIt) {
  game::GameSettings gs;
  game::apply_script_settings(
      game::parse_script("set aperture_blades 6\nset aperture_rotation 15\nset aperture_ratio "
                         "1.5\nduration 1\n",
                         "s"),
      gs);
  EXPECT_EQ(gs.aperture.blades, 6);
  EXPECT_FLOAT_EQ(gs.aperture.rotation_deg, 15.0f);
  EXPECT_FLOAT_EQ(gs.aperture.ratio, 1.5f);
  postfx::CocSettings coc;
  coc.lens.aperture = gs.aperture;
  for (const postfx::MethodInfo* m : postfx::methods()) {
    const postfx::DofSettings s = game::dof_settings(game::make_choice(m->name), coc);
    EXPECT_EQ(postfx::validate(s), "") << m->name;
    EXPECT_EQ(s.coc.lens.aperture.blades, m->shapes_aperture ? 6 : 0) << m->name;
  }
  EXPECT_THROW(game::apply_script_settings(
                   game::parse_script("set aperture_blades 2\nduration 1\n", "s"), gs),
               game::ScriptError);
}

TEST(DofChoice, QualityPicksTheMethodsTierPreset) {
  game::DofChoice c = game::make_choice("gaussian", "low");
  EXPECT_EQ(c.params.at("taps"), 7);
  game::set_quality(c, "high");
  EXPECT_EQ(c.quality, "high");
  EXPECT_EQ(c.params.at("taps"), 25);
  c.params["sigma"] = 1.5;
  game::set_quality(c, "medium");  // the tier sets taps only: sigma stays
  EXPECT_EQ(c.params.at("taps"), 13);
  EXPECT_EQ(c.params.at("sigma"), 1.5);
  const game::DofChoice p = game::make_choice("poisson", "high");
  EXPECT_EQ(p.params.at("points"), 64);
  // Parameters the method does not have stay out of its settings.
  game::DofChoice mixed = game::make_choice("circular", "high");
  mixed.params["taps"] = 7;
  const postfx::DofSettings s = game::dof_settings(mixed, {});
  EXPECT_EQ(s.method, "circular");
  EXPECT_EQ(s.params.count("taps"), 0u);
  EXPECT_EQ(s.params.at("radius"), 12);
  EXPECT_EQ(postfx::validate(s), "");
  EXPECT_THROW(game::make_choice("hexagonal"), std::invalid_argument);
  // The game starts with the default method: layered (issue 11).
  EXPECT_EQ(game::DofChoice{}.method, postfx::default_method().name);
  EXPECT_EQ(game::DofChoice{}.method, "layered");
}

TEST(DofSetCoc, MatchesAFreshChainWithThatLens) {
  const int w = 64, h = 40;
  postfx::RgbImage color(w, h), out_set(w, h), out_fresh(w, h);
  postfx::Plane depth(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c)
        color.c[static_cast<std::size_t>(c)].at(x, y) =
            static_cast<float>((x * 7 + y * 3 + c * 5) % 11);
      depth.at(x, y) = x < w / 2 ? 1.5f : 30.0f;
    }
  game::DofChoice choice;
  choice.threads = 1;
  postfx::CocSettings a, b;
  a.lens = {50, 8, 10, 36};
  b.lens = {85, 1.4f, 1.5f, 36};
  postfx::DepthOfField changed(game::dof_settings(choice, a));
  changed.apply(color.view(), depth.view(), out_set.view());  // buffers prepared with lens a
  changed.set_coc(b);
  changed.apply(color.view(), depth.view(), out_set.view());
  postfx::DepthOfField fresh(game::dof_settings(choice, b));
  fresh.apply(color.view(), depth.view(), out_fresh.view());
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(out_set.c[static_cast<std::size_t>(c)].at(x, y),
                  out_fresh.c[static_cast<std::size_t>(c)].at(x, y));
  b.lens.f_number = 0;
  EXPECT_THROW(changed.set_coc(b), std::invalid_argument);
}

TEST(FramePath, DisplayPixelsDoNotDependOnTheThreadCount) {
  const engine::Scene scene = engine::load_gltf(kScenes + "/atrium.glb");
  game::GameSettings settings;
  settings.width = 200;
  settings.height = 113;  // odd: the helper thread's half is not the main thread's
  game::Game game(scene, settings);
  std::vector<std::uint8_t> first[2];  // final, CoC view
  for (int threads : {1, 2, 3}) {
    game::FramePath path(scene, threads);
    for (int v = 0; v < 2; ++v) {
      settings.view = v == 0 ? game::DebugView::Final : game::DebugView::Coc;
      path.render(game.camera(), settings, game.coc(), 1.0f);
      if (threads == 1) first[v] = path.rgba();
      EXPECT_EQ(path.rgba(), first[v]) << threads << " threads, view " << v;
    }
  }
  ASSERT_EQ(first[0].size(), 200u * 113u * 4u);
  EXPECT_NE(first[0], first[1]);
  EXPECT_NE(std::count(first[0].begin(), first[0].end(), std::uint8_t{0}),
            static_cast<std::ptrdiff_t>(first[0].size()));  // not blank
}

// --- the iron sights in the frame --------------------------------------------------------

// A frame of sky only (an empty scene) with the sights fully up, at 1280x720, through the CPU
// path with the layered method, twice with the same lens: with the sights and without.
struct SightsShot {
  int w = 1280, h = 720;
  postfx::CocSettings coc;
  engine::Frame frame;               // the sharp frame the depth of field read, sights in
  std::vector<float> with, without;  // the output's green channel
  float probe_m = 0;

  explicit SightsShot(float focus_m) {
    const engine::Scene sky;
    game::GameSettings settings;
    settings.width = w;
    settings.height = h;
    settings.threads = 2;
    game::Game game(sky, settings);
    game::FramePath path(sky, 2);
    // A lens whose blur at the sights stays under the clamp (24 px): 35 mm at f/8.
    coc = game.coc();
    coc.lens = {35.0f, 8.0f, focus_m, settings.sensor_width_mm};
    coc.max_coc_px = settings.max_coc_px;
    auto green = [&] {
      std::vector<float> g(static_cast<std::size_t>(w) * h);
      for (int y = 0; y < h; ++y)
        std::copy_n(path.blurred().c[1].row(y), w, g.begin() + static_cast<std::ptrdiff_t>(y) * w);
      return g;
    };
    path.render(game.camera(), settings, coc, 0.0f);
    without = green();
    path.render(game.camera(), settings, coc, 1.0f);
    with = green();
    frame = path.frame();
    probe_m = path.probe(game::ProbeSettings{});
  }
  // How opaque the sights are at a pixel: the output's step from the sky without them to the
  // sights' metal (so the sky's gradient cancels).
  float opacity(int x, int y) const {
    const std::size_t i = static_cast<std::size_t>(y) * w + x;
    const float sky = without[i], metal = game::SightsLook{}.metal.g;
    return (sky - with[i]) / (sky - metal);
  }
  // The 10 %-90 % width of the opacity's rise along row y, left to right from x0 to x1.
  float edge_width(int y, int x0, int x1) const {
    float at10 = -1, at90 = -1;
    for (int x = x0; x < x1 && at90 < 0; ++x) {
      const float a = opacity(x, y), b = opacity(x + 1, y);
      auto cross = [&](float level, float& at) {
        if (at < 0 && a < level && b >= level) at = static_cast<float>(x) + (level - a) / (b - a);
      };
      cross(0.1f, at10);
      cross(0.9f, at90);
    }
    return at10 >= 0 && at90 >= 0 ? at90 - at10 : -1;
  }
  // The CoC there (full-res px), as postfx's thin lens gives it.
  float coc_px(float depth_m) const {
    const float scale = postfx::thin_lens_scale_px(coc.lens, w);
    return std::min(coc.max_coc_px, std::abs(scale * (1 - coc.lens.focus_m / depth_m)));
  }
};

// A disc's edge across a straight boundary rises from 10 % to 90 % over 0.687 of its diameter
// (the chord's segment area is 10 % of the disc's at 0.687 of the radius from its centre).
constexpr float kDiscEdge10To90 = 0.687f;

TEST(Sights, AreInTheDepthBufferAndNotInTheProbe) {
  const SightsShot shot(50.0f);
  const game::SightsLook look;
  const int cx = shot.w / 2, cy = shot.h / 2;  // 720 lines: the sights' pixels are 1:1
  auto depth = [&](int x, int y) { return shot.frame.depth()[y * shot.frame.stride() + x]; };
  EXPECT_EQ(depth(cx - 50, cy + 60), look.rear_m);  // a rear block
  EXPECT_EQ(depth(cx + 50, cy + 60), look.rear_m);  // the other
  EXPECT_EQ(depth(cx, cy + 30), look.front_m);      // the front post
  EXPECT_EQ(depth(cx - 7, cy + 60), kInf);          // the notch: sky
  EXPECT_EQ(depth(cx - 150, cy + 60), kInf);
  EXPECT_LT(shot.frame.green()[(cy + 60) * shot.frame.stride() + cx - 50], 0.01f);  // metal
  // The post's tip is the point of aim, but the probe reads what it points at: the sky.
  EXPECT_EQ(shot.probe_m, game::ProbeSettings{}.far_focus_m);
  // Lowered, nothing of them is drawn.
  game::SightsLayer layer;
  game::draw_sights(0.0f, look, shot.frame, layer);
  EXPECT_TRUE(layer.empty());
}

TEST(Sights, BlurWithTheFocusAsThroughTheLens) {
  const int cx = 640, cy = 360;
  // Focused on a far target: the rear sight (0.3 m) is far before the focus, and its outer
  // edge spreads as a disc of its CoC (18 px here) would.
  const SightsShot far(50.0f);
  const float rear_coc = far.coc_px(0.3f);
  ASSERT_GT(rear_coc, 12.0f);
  ASSERT_LT(rear_coc, far.coc.max_coc_px);
  const float far_edge = far.edge_width(cy + 60, cx - 140, cx - 60);
  EXPECT_NEAR(far_edge, kDiscEdge10To90 * rear_coc, 0.1f * kDiscEdge10To90 * rear_coc);
  // Focused on the rear sight: its edge is sharp, and the front post (0.6 m, behind the
  // focus now) is soft: its middle no longer fully covers the sky.
  const SightsShot rear(0.3f);
  EXPECT_GT(rear.edge_width(cy + 60, cx - 140, cx - 60), 0.0f);
  EXPECT_LT(rear.edge_width(cy + 60, cx - 140, cx - 60), 1.5f);
  EXPECT_GT(rear.coc_px(0.6f), 6.0f);
  EXPECT_LT(rear.opacity(cx, cy + 8), 0.9f);
  // Focused on the front post: the post is sharp, its middle opaque, its edge within a pixel
  // or so (the row is clear of the rear sight's blur, 4.5 px at this focus).
  const SightsShot front(0.6f);
  EXPECT_GT(front.opacity(cx, cy + 8), 0.95f);
  const float post_edge = front.edge_width(cy + 8, cx - 10, cx);
  EXPECT_GT(post_edge, 0.0f);
  EXPECT_LT(post_edge, 1.5f);
}

// --- a headless scripted run ------------------------------------------------------------

TEST(Headless, AimDownSightsFocusFollowsTheScript) {
  const engine::Scene scene = engine::load_gltf(kScenes + "/atrium.glb");
  const game::Script script = game::load_script(std::string(BOKEH_GAME_ASSETS) + "/ads_atrium.txt");
  game::GameSettings settings;
  settings.width = 192;
  settings.height = 108;
  settings.threads = 2;
  const auto out = std::filesystem::temp_directory_path() / "bokeh_test_game_headless";
  std::filesystem::remove_all(out);
  game::HeadlessOptions options;
  options.out_dir = out.string();
  options.progress = false;
  options.frame_every = 10;
  const std::vector<game::FrameRecord> frames =
      game::run_headless(scene, script, settings, options);
  ASSERT_EQ(frames.size(), 80u);  // 4 s at 20 fps
  auto at = [&](double t) {
    for (const auto& f : frames)
      if (f.sim_time_s >= t - 1e-6) return f;
    return frames.back();
  };
  // Before aiming: the manual focus (8 m), the hip lens.
  EXPECT_FALSE(at(0.4).aiming);
  EXPECT_NEAR(at(0.4).focus_m, 8.0f, 0.05f);
  // Aimed at the wall 3.5 m away (the eye at x = -12, the wall's face at x = -15.5): the
  // probe reads it, and pull_time (0.3 s) after the aim the focus is there.
  const game::FrameRecord aimed = at(0.5 + 0.3 + 0.1);
  EXPECT_TRUE(aimed.aiming);
  EXPECT_NEAR(aimed.crosshair_m, 3.5f, 0.05f);
  EXPECT_NEAR(aimed.focus_m, 3.5f, 0.1f);
  EXPECT_NEAR(at(1.45).focus_m, 3.5f, 0.05f);
  EXPECT_LT(at(1.45).f_number, settings.aim.hip_f_number / 2);
  EXPECT_GT(at(1.45).focal_length_mm, 1.8f * at(0.4).focal_length_mm);  // zoomed in
  // Mid-pull it is between the two, never beyond the wall.
  for (const auto& f : frames)
    if (f.sim_time_s > 0.5 && f.sim_time_s < 1.5) {
      EXPECT_GE(f.focus_m, 3.5f - 0.05f);
      EXPECT_LE(f.focus_m, 8.0f + 0.05f);
    }
  // Released: back to the manual focus; then the wheel pulls it to 4 m.
  EXPECT_NEAR(at(1.78).focus_m, 8.0f, 0.6f);
  EXPECT_NEAR(at(2.25).focus_m, 4.0f, 0.05f);
  // Aimed at the sky: far focus.
  EXPECT_GT(at(3.7).crosshair_m, 150.0f);
  EXPECT_GT(at(3.7).focus_m, 100.0f);
  // Frames and timings on disk.
  EXPECT_TRUE(std::filesystem::exists(out / "frame_00000.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "frame_00070.png"));
  std::ifstream csv(out / "timing.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 81);
  std::filesystem::remove_all(out);
}

TEST(Headless, GamepadScriptWalksTurnsAimsAndFocuses) {
  const engine::Scene scene = engine::load_gltf(kScenes + "/atrium.glb");
  const game::Script script =
      game::load_script(std::string(BOKEH_GAME_ASSETS) + "/gamepad_atrium.txt");
  game::GameSettings settings;
  settings.width = 192;
  settings.height = 108;
  settings.threads = 2;
  game::HeadlessOptions options;
  options.progress = false;
  const std::vector<game::FrameRecord> frames =
      game::run_headless(scene, script, settings, options);
  auto at = [&](double t) {
    for (const auto& f : frames)
      if (f.sim_time_s >= t - 1e-6) return f;
    return frames.back();
  };
  // The left stick forward for 1 s: about 4 m east at walking speed (4 m/s).
  const float walked = at(1.15).eye.x - at(0.05).eye.x;
  EXPECT_GT(walked, 3.5f);
  EXPECT_LT(walked, 4.5f);
  EXPECT_NEAR(at(1.15).eye.z, at(0.05).eye.z, 0.01f);
  // The right stick at its rim for 0.25 s: 45 degrees to the right (180 degrees a second).
  EXPECT_NEAR(at(1.5).yaw_deg - at(1.15).yaw_deg, 45.0f, 2.0f);
  // The left trigger half way: the sights half way up, the zoom and aperture half way.
  const game::FrameRecord half = at(1.95);
  EXPECT_TRUE(half.aiming);
  EXPECT_FLOAT_EQ(half.aim_blend, 0.5f);
  EXPECT_NEAR(half.focal_length_mm, 1.5f * at(1.4).focal_length_mm, 0.01f);
  EXPECT_NEAR(half.f_number, std::sqrt(settings.aim.hip_f_number * settings.aim.aim_f_number),
              1e-3f);
  // The right bumper held and the stick up for 1 s: 8 notches nearer, 8 m to 2 m.
  EXPECT_NEAR(at(2.55).focus_m, 8.0f, 0.1f);
  EXPECT_NEAR(at(3.95).focus_m, 2.0f, 0.05f);
  EXPECT_NEAR(at(3.95).yaw_deg, at(2.55).yaw_deg, 1e-3f);  // focusing, not looking
}

}  // namespace

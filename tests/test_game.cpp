// The game sample without a window: focus pull, crosshair probe, input mapping, aim down
// sights, the fixed-step clock, collision, scripts, and a headless scripted run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <vector>

#include "engine/scene.h"
#include "game/clock.h"
#include "game/collision.h"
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
  game::Actions a = game::map_input(in, b);
  EXPECT_NEAR(a.move.x, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(a.move.y, std::sqrt(0.5f), 1e-6f);
  in.press(game::Key::S);  // forward and back cancel
  a = game::map_input(in, b);
  EXPECT_FLOAT_EQ(a.move.y, 0.0f);
  EXPECT_FLOAT_EQ(a.move.x, 1.0f);
  in.press(game::Key::Shift);
  in.press(game::Key::MouseRight);
  a = game::map_input(in, b);
  EXPECT_TRUE(a.sprint);
  EXPECT_TRUE(a.aim);
}

TEST(Input, TogglesFireOnceAndHeldKeysStay) {
  game::InputState in;
  game::Bindings b;
  in.press(game::Key::F1);
  in.press(game::Key::F);
  EXPECT_TRUE(game::map_input(in, b).toggle_ui);
  EXPECT_TRUE(game::map_input(in, b).toggle_fly);
  in.consume();
  in.press(game::Key::F1);  // still held: a repeat is not a new press
  EXPECT_FALSE(game::map_input(in, b).toggle_ui);
  EXPECT_TRUE(in.down(game::Key::F1));
  in.release(game::Key::F1);
  in.press(game::Key::F1);
  EXPECT_TRUE(game::map_input(in, b).toggle_ui);
}

TEST(Input, MouseLooksAndWheelFocuses) {
  game::InputState in;
  game::Bindings b;
  b.look_deg_per_px = 0.1f;
  in.add_mouse({50, 20});  // right and down
  in.add_scroll(2);
  game::Actions a = game::map_input(in, b);
  EXPECT_FLOAT_EQ(a.look_deg.x, 5.0f);
  EXPECT_FLOAT_EQ(a.look_deg.y, -2.0f);  // down on screen looks down
  EXPECT_FLOAT_EQ(a.focus_notches, 2.0f);
  b.invert_y = true;
  EXPECT_FLOAT_EQ(game::map_input(in, b).look_deg.y, 2.0f);
  in.consume();
  a = game::map_input(in, b);
  EXPECT_FLOAT_EQ(a.look_deg.x, 0.0f);
  EXPECT_FLOAT_EQ(a.focus_notches, 0.0f);
  // Rebinding moves the action.
  b.aim = game::Key::MouseLeft;
  in.press(game::Key::MouseRight);
  EXPECT_FALSE(game::map_input(in, b).aim);
  EXPECT_EQ(game::key_from_name("mouse_right"), game::Key::MouseRight);
  EXPECT_FALSE(game::key_from_name("hyperspace").has_value());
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
  EXPECT_EQ(message("fps 30\nat 1 press hyperspace\n"), "bad.txt:2: unknown key 'hyperspace'");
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
}

// --- the lens changes every frame ------------------------------------------------------

// The game's quality is the registry's tier presets; a method switch keeps the tier.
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
      path.render(game.camera(), settings, game.coc());
      if (threads == 1) first[v] = path.rgba();
      EXPECT_EQ(path.rgba(), first[v]) << threads << " threads, view " << v;
    }
  }
  ASSERT_EQ(first[0].size(), 200u * 113u * 4u);
  EXPECT_NE(first[0], first[1]);
  EXPECT_NE(std::count(first[0].begin(), first[0].end(), std::uint8_t{0}),
            static_cast<std::ptrdiff_t>(first[0].size()));  // not blank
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

}  // namespace

// The game under abuse, without a window: frames of 1x1 and other slivers on every method and
// view, a script of 10^5 events with huge mouse deltas, pointer and focus handling (no look
// jump after focus comes back), frame-time statistics in constant memory, and a short soak
// whose resident memory must stay flat.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "game/game.h"
#include "game/headless.h"
#include "game/input.h"
#include "game/script.h"
#include "game/window_input.h"
#include "postfx/methods.h"

namespace {

const std::string kScenes = BOKEH_SCENE_DIR;

const engine::Scene& atrium() {
  static const engine::Scene scene = engine::load_gltf(kScenes + "/atrium.glb");
  return scene;
}

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// --- tiny frames ------------------------------------------------------------------------

// What a window resized to a sliver renders: every method, every view, on 1 and 2 threads
// (the tone map's helper thread takes half of a one-row frame: none).
TEST(GameAbuse, SliversOfFramesRenderOnEveryMethodAndView) {
  const engine::Scene& scene = atrium();
  const int sizes[][2] = {{1, 1}, {1, 9}, {9, 1}, {2, 2}, {3, 2}, {17, 1}};
  game::Game game(scene, game::GameSettings{});
  game::GameSettings& s = game.settings();  // the camera's aspect follows its size
  for (int threads : {1, 2}) {
    game::FramePath path(scene, threads);
    for (const postfx::MethodInfo* m : postfx::methods())
      for (auto [w, h] : sizes)
        for (game::DebugView view : {game::DebugView::Final, game::DebugView::Coc,
                                     game::DebugView::Depth, game::DebugView::Sharp}) {
          SCOPED_TRACE(m->name + " " + std::to_string(w) + "x" + std::to_string(h) + " view " +
                       game::to_string(view) + ", threads " + std::to_string(threads));
          s.width = w;
          s.height = h;
          s.dof = game::make_choice(m->name);
          s.view = view;
          path.render(game.camera(), s, game.coc(), game.ads().blend());
          ASSERT_EQ(path.frame().width(), w);
          ASSERT_EQ(path.frame().height(), h);
          ASSERT_EQ(path.rgba().size(), static_cast<std::size_t>(w) * h * 4);
          if (view == game::DebugView::Final) {
            for (const auto& plane : path.blurred().c)
              for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                  ASSERT_TRUE(std::isfinite(plane.at(x, y)));
                }
          }
          EXPECT_TRUE(std::isfinite(path.probe(game.ads().probe())));
        }
  }
}

// The same frame path grown and shrunk every frame (a resize storm) gives what a fresh one
// gives at each size.
TEST(GameAbuse, AResizeStormGivesWhatAFreshPathGives) {
  const engine::Scene& scene = atrium();
  game::Game game(scene, game::GameSettings{});
  game::GameSettings& s = game.settings();
  game::FramePath stormed(scene, 2);
  std::mt19937 rng(5);
  for (int i = 0; i < 24; ++i) {
    s.width = i % 6 == 0 ? 1 : 1 + static_cast<int>(rng() % 160);
    s.height = i % 6 == 3 ? 1 : 1 + static_cast<int>(rng() % 90);
    stormed.render(game.camera(), s, game.coc(), game.ads().blend());
    game::FramePath fresh(scene, 2);
    fresh.render(game.camera(), s, game.coc(), game.ads().blend());
    ASSERT_EQ(stormed.rgba(), fresh.rgba()) << s.width << "x" << s.height;
  }
}

TEST(GameAbuse, HeadlessRunAtOnePixel) {
  const game::Script script = game::load_script(std::string(BOKEH_GAME_ASSETS) + "/ads_atrium.txt");
  game::GameSettings s;
  s.width = 1;
  s.height = 1;
  s.threads = 2;
  game::HeadlessOptions o;
  o.progress = false;
  const auto frames = game::run_headless(atrium(), script, s, o);
  ASSERT_EQ(frames.size(), 80u);
  for (const auto& f : frames) {
    EXPECT_TRUE(std::isfinite(f.crosshair_m));
    EXPECT_TRUE(std::isfinite(f.focus_m) && f.focus_m > 0);
  }
}

// --- a flood of events ------------------------------------------------------------------

// 10^5 events in 20 s: key presses and releases in any order, mouse deltas up to 10^6 px and
// some of 10^38 (four in one step overflow a float to infinity), scrolls of +-50 notches.
TEST(GameAbuse, AHundredThousandEventsWithHugeMouseDeltas) {
  std::string text = "fps 10\nduration 20\n";
  const char* keys[] = {"w", "a", "s", "d", "space", "shift", "ctrl", "f", "mouse_right", "m", "v"};
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> t(0.0, 19.9), u(-1.0, 1.0);
  char line[128];
  for (int i = 0; i < 100000; ++i) {
    const int kind = static_cast<int>(rng() % 4);
    const double at = t(rng);
    if (kind == 0)
      std::snprintf(line, sizeof line, "at %.4f press %s\n", at, keys[rng() % 11]);
    else if (kind == 1)
      std::snprintf(line, sizeof line, "at %.4f release %s\n", at, keys[rng() % 11]);
    else if (kind == 2)
      std::snprintf(line, sizeof line, "at %.4f mouse %.1f %.1f\n", at, 1e6 * u(rng), 1e6 * u(rng));
    else
      std::snprintf(line, sizeof line, "at %.4f scroll %.2f\n", at, 50 * u(rng));
    text += line;
  }
  for (int i = 0; i < 4; ++i) text += "at 10.01 mouse 1e38 -1e38\nat 10.01 scroll 1e38\n";
  const game::Script script = game::parse_script(text, "flood");
  ASSERT_EQ(script.events.size(), 100008u);
  game::GameSettings s;
  s.width = 32;
  s.height = 18;
  s.threads = 1;
  game::HeadlessOptions o;
  o.progress = false;
  const auto frames = game::run_headless(atrium(), script, s, o);
  ASSERT_EQ(frames.size(), 200u);
  for (const auto& f : frames) {
    SCOPED_TRACE("frame " + std::to_string(f.frame));
    ASSERT_TRUE(finite(f.eye));
    ASSERT_TRUE(std::isfinite(f.yaw_deg));
    ASSERT_TRUE(std::abs(f.pitch_deg) <= 89.0f);
    ASSERT_TRUE(std::isfinite(f.focus_m) && f.focus_m > 0);
    ASSERT_TRUE(std::isfinite(f.focal_length_mm) && f.focal_length_mm > 0);
  }
}

// --- pointer and focus ------------------------------------------------------------------

TEST(MouseLook, CapturedMotionLooksAndFreeMotionDoesNot) {
  game::MouseLook look;
  game::InputState in;
  look.cursor(100, 100, in);  // free: only a reference
  look.cursor(400, 100, in);
  EXPECT_EQ(in.mouse_px(), glm::vec2(0, 0));
  look.capture(true);
  look.cursor(700, 300, in);  // the first position after capturing is a reference too
  EXPECT_EQ(in.mouse_px(), glm::vec2(0, 0));
  look.cursor(710, 295, in);
  EXPECT_EQ(in.mouse_px(), glm::vec2(10, -5));
}

// Alt-Tab away with a key held and the mouse captured, the pointer wandering 5000 px over
// other windows, then back: no key stays held, nothing is captured until the player clicks,
// and the first captured move after is the move itself, not the wander.
TEST(MouseLook, FocusLossReleasesKeysAndCaptureWithNoLookJumpAfter) {
  game::MouseLook look;
  game::InputState in;
  look.capture(true);
  look.cursor(0, 0, in);
  in.press(game::Key::W);
  in.press(game::Key::MouseRight);
  look.focus(false, in);
  EXPECT_FALSE(look.captured());
  EXPECT_FALSE(in.down(game::Key::W));
  EXPECT_FALSE(in.down(game::Key::MouseRight));
  look.cursor(5000, 5000, in);
  look.focus(true, in);
  look.cursor(5003, 5004, in);
  EXPECT_EQ(in.mouse_px(), glm::vec2(0, 0)) << "moves before the click are not looks";
  look.capture(true);  // the click on the scene
  look.cursor(5003, 5004, in);
  look.cursor(5005, 5001, in);
  EXPECT_EQ(in.mouse_px(), glm::vec2(2, -3));
  // A position that is not a number is dropped and is no reference.
  look.cursor(std::nan(""), 0, in);
  look.cursor(9000, 9000, in);
  EXPECT_EQ(in.mouse_px(), glm::vec2(2, -3));
}

TEST(WindowSize, MinimisedRendersNothingAndAnyPixelCountRenders) {
  EXPECT_FALSE(game::render_size_for(0, 0).render);  // minimised (Windows, some X servers)
  EXPECT_FALSE(game::render_size_for(0, 720).render);
  EXPECT_FALSE(game::render_size_for(-1, 5).render);
  const game::RenderSize one = game::render_size_for(1, 1);
  EXPECT_TRUE(one.render);
  EXPECT_EQ(one.width, 1);
  EXPECT_EQ(one.height, 1);
  const game::RenderSize big = game::render_size_for(3840, 2160);
  EXPECT_EQ(big.width, 3840);
  EXPECT_EQ(big.height, 2160);
}

// --- constant memory --------------------------------------------------------------------

TEST(FrameTimeStats, MeanExtremesAndQuantilesWithoutKeepingTheTimes) {
  game::FrameTimeStats stats;
  EXPECT_EQ(stats.quantile_ms(0.5), 0.0);
  std::vector<double> times;
  std::mt19937 rng(3);
  std::lognormal_distribution<double> d(2.0, 0.6);  // around 7 ms, a long tail
  for (int i = 0; i < 20001; ++i) times.push_back(d(rng));
  for (double t : times) stats.add(t);
  double sum = 0;
  for (double t : times) sum += t;
  std::sort(times.begin(), times.end());
  EXPECT_EQ(stats.count(), 20001);
  EXPECT_NEAR(stats.mean_ms(), sum / 20001, 1e-9 * sum);
  EXPECT_EQ(stats.min_ms(), times.front());
  EXPECT_EQ(stats.max_ms(), times.back());
  for (double q : {0.01, 0.5, 0.9, 0.99}) {
    const double exact = times[static_cast<std::size_t>(q * 20001)];
    EXPECT_NEAR(stats.quantile_ms(q), exact, 0.006 * exact) << "quantile " << q;
  }
  EXPECT_EQ(stats.quantile_ms(1.0), stats.max_ms());
}

// A room of two triangles' floor and one wall: frames cost little, so a short soak has many.
engine::Scene small_room() {
  engine::Scene scene;
  engine::Mesh floor;
  floor.positions = {{-20, 0, -20}, {20, 0, -20}, {20, 0, 20}, {-20, 0, 20},
                     {-20, 0, -8},  {20, 0, -8},  {20, 6, -8}, {-20, 6, -8}};
  floor.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0},
                   {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  floor.indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7};
  scene.meshes.push_back(floor);
  return scene;
}

// A short soak: a walk with aiming and focus again and again for 4 s, nothing kept per frame.
// Resident memory from a tenth in to the end must not grow by more than kBound. Keeping each
// frame's record (what run_headless did before) grew it about 290 bytes a frame, over kBound
// in any run of more than 1800 frames (this one has several thousand on a quiet machine).
TEST(Headless, SoakKeepsResidentMemoryFlat) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "a sanitizer keeps freed memory resident (ASan's quarantine, TSan's shadow)";
#endif
  const engine::Scene scene = small_room();
  const game::Script script = game::parse_script(
      "fps 30\nduration 2\n"
      "at 0 pose 0 1.7 5 yaw 0 pitch 0\nat 1 pose 2 1.7 0 yaw 20 pitch -5\n"
      "at 2 pose 0 1.7 5 yaw 0 pitch 0\n"
      "at 0.3 press mouse_right\nat 0.9 release mouse_right\nat 1.2 scroll 3\n"
      "at 1.5 press w\nat 1.9 release w\n",
      "soak");
  game::GameSettings s;
  s.width = 24;
  s.height = 14;
  s.threads = 1;
  game::HeadlessOptions o;
  o.progress = false;
  o.soak_s = 4;
  const game::HeadlessSummary sum = game::play_headless(scene, script, s, o);
  ASSERT_GT(sum.rss_end_bytes, 0u) << "no /proc/self/statm";
  EXPECT_GE(sum.laps, 2);
  EXPECT_EQ(sum.frame_ms.count(), sum.frames);
  EXPECT_GE(sum.wall_s, 4.0);
  EXPECT_GE(sum.rss_max_bytes, sum.rss_end_bytes);
  constexpr double kBound = 512 * 1024;
  const double growth =
      static_cast<double>(sum.rss_end_bytes) - static_cast<double>(sum.rss_start_bytes);
  std::printf(
      "soak: %ld frames in %d laps, %.1f s, %.3f ms a frame; RSS %.2f -> %.2f MiB (%+.0f KiB)\n",
      sum.frames, sum.laps, sum.wall_s, sum.frame_ms.mean_ms(), sum.rss_start_bytes / 1048576.0,
      sum.rss_end_bytes / 1048576.0, growth / 1024);
  EXPECT_LE(growth, kBound);
}

}  // namespace

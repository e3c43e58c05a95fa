// The game's frame path on its GL stage (dofgame's, game/app/gl_stage.cpp) on headless EGL:
// the tone map's helper thread over the GL path's read-back frame gives the same pixels on
// one thread or several (this suite also runs under ThreadSanitizer), and the GL stage takes
// frames from 1x1 up through a resize storm as a fresh stage does.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "game/game.h"
#include "gl_stage.h"
#include "gl_test_context.h"

namespace {

const engine::Scene& atrium() {
  static const engine::Scene scene =
      engine::load_gltf(std::string(BOKEH_SCENE_DIR) + "/atrium.glb");
  return scene;
}

std::unique_ptr<game::FramePath> gl_path(int threads) {
  auto path = std::make_unique<game::FramePath>(atrium(), threads);
  std::string why;
  auto stage = gamewin::make_gl_stage(atrium(), why);
  EXPECT_TRUE(stage) << why;
  path->set_gl_stage(std::move(stage));
  return path;
}

TEST(GameGl, DisplayPixelsDoNotDependOnTheThreadCount) {
  REQUIRE_GL_CONTEXT();
  game::GameSettings s;
  s.width = 200;
  s.height = 113;  // odd: the helper thread's half is not the main thread's
  s.path = game::FramePathKind::Gl;
  s.aim.hip_f_number = 1.4f;  // focused near, wide open: the far atrium is well blurred
  s.manual_focus_m = 0.5f;
  game::Game game(atrium(), s);
  std::vector<std::uint8_t> first[3];
  const game::DebugView views[] = {game::DebugView::Final, game::DebugView::Coc,
                                   game::DebugView::Sharp};
  for (int threads : {1, 2, 3}) {
    const auto path = gl_path(threads);
    for (int v = 0; v < 3; ++v) {
      s.view = views[v];
      path->render(game.camera(), s, game.coc(), game.ads().blend());
      if (threads == 1) first[v] = path->rgba();
      EXPECT_EQ(path->rgba(), first[v]) << threads << " threads, view " << v;
    }
  }
  ASSERT_EQ(first[0].size(), 200u * 113u * 4u);
  EXPECT_NE(first[0], first[1]);
  EXPECT_NE(first[0], first[2]);  // blurred against sharp
}

TEST(GameGl, SliversAndAResizeStormOnTheGlStage) {
  REQUIRE_GL_CONTEXT();
  game::GameSettings s;
  s.path = game::FramePathKind::Gl;
  const auto stormed_path = gl_path(2);
  game::FramePath& stormed = *stormed_path;
  std::mt19937 rng(8);
  const int fixed[][2] = {{1, 1}, {1, 9}, {9, 1}, {2, 2}, {3, 2}};
  for (int i = 0; i < 17; ++i) {
    if (i < 5) {
      s.width = fixed[i][0];
      s.height = fixed[i][1];
    } else {
      s.width = 1 + static_cast<int>(rng() % 160);
      s.height = 1 + static_cast<int>(rng() % 90);
    }
    SCOPED_TRACE(std::to_string(s.width) + "x" + std::to_string(s.height));
    game::Game game(atrium(), s);
    stormed.render(game.camera(), s, game.coc(), game.ads().blend());
    ASSERT_EQ(stormed.rgba().size(), static_cast<std::size_t>(s.width) * s.height * 4);
    for (const auto& plane : stormed.blurred().c)
      for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
          ASSERT_TRUE(std::isfinite(plane.at(x, y)));
        }
    EXPECT_TRUE(std::isfinite(stormed.probe(game.ads().probe())));
    const auto fresh = gl_path(2);
    fresh->render(game.camera(), s, game.coc(), game.ads().blend());
    EXPECT_EQ(stormed.rgba(), fresh->rgba());
  }
}

}  // namespace

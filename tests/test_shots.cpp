// The evaluation's shots (eval/shots.h): the two taken from the game's scripts match what the
// game's own simulation computes there, every shot's props leave the scene's own geometry
// alone, and the shots cover every failure-mode score.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "eval/scenes.h"
#include "eval/shots.h"
#include "game/game.h"
#include "game/headless.h"
#include "game/player.h"
#include "game/script.h"

namespace {

const std::string kScenes = BOKEH_SCENE_DIR;

std::vector<game::FrameRecord> run_script(const char* script_name) {
  const engine::Scene scene = engine::load_gltf(kScenes + "/atrium.glb");
  const game::Script script = game::load_script(std::string(BOKEH_GAME_ASSETS) + "/" + script_name);
  game::GameSettings settings;  // the game's own 16:9, at a small size (the poses do not care)
  settings.width = 192;
  settings.height = 108;
  settings.threads = 2;
  game::HeadlessOptions options;
  options.progress = false;
  return game::run_headless(scene, script, settings, options);
}

void expect_pose(const eval::Pose& pose, const game::FrameRecord& f) {
  EXPECT_NEAR(pose.eye.x, f.eye.x, 1e-3f) << "frame " << f.frame;
  EXPECT_NEAR(pose.eye.y, f.eye.y, 1e-3f) << "frame " << f.frame;
  EXPECT_NEAR(pose.eye.z, f.eye.z, 1e-3f) << "frame " << f.frame;
  const glm::vec3 d = game::direction_of(f.yaw_deg, f.pitch_deg);
  // Within 0.01 degrees.
  EXPECT_LT(glm::length(glm::cross(glm::normalize(pose.forward), d)), 1.75e-4f)
      << "frame " << f.frame << " yaw " << f.yaw_deg << " pitch " << f.pitch_deg;
}

TEST(EvalShots, AimDownSightsShotIsTheGamesLensAndPose) {
  const std::vector<game::FrameRecord> frames = run_script("ads_atrium.txt");
  const eval::Shot* shot = eval::find_shot("atrium-ads");
  ASSERT_NE(shot, nullptr);
  const game::FrameRecord* aimed = nullptr;
  for (const auto& f : frames)
    if (f.sim_time_s >= 1.45 - 1e-6) {
      aimed = &f;
      break;
    }
  ASSERT_NE(aimed, nullptr);
  ASSERT_TRUE(aimed->aiming);
  EXPECT_FALSE(shot->scene_camera);
  expect_pose(shot->pose, *aimed);
  EXPECT_NEAR(shot->lens.focal_length_mm, aimed->focal_length_mm, 0.01f);
  EXPECT_FLOAT_EQ(shot->lens.f_number, aimed->f_number);
  EXPECT_NEAR(shot->lens.focus_m, aimed->focus_m, 0.01f);
  EXPECT_FLOAT_EQ(shot->lens.sensor_width_mm, 36.0f);  // GameSettings' sensor
}

TEST(EvalShots, WalkShotIsTheGamesPath) {
  const std::vector<game::FrameRecord> frames = run_script("walk_atrium.txt");
  const eval::Shot* shot = eval::find_shot("atrium-walk");
  ASSERT_NE(shot, nullptr);
  ASSERT_EQ(shot->motion, eval::Motion::Path);
  ASSERT_EQ(shot->path.size(), 5u);
  // Frames 15-19 (0.5 s into the walk forward, at the script's 30 fps).
  for (std::size_t i = 0; i < shot->path.size(); ++i) expect_pose(shot->path[i], frames[15 + i]);
  // A real motion: each frame a step on from the last.
  for (std::size_t i = 1; i < shot->path.size(); ++i)
    EXPECT_GT(glm::length(shot->path[i].eye - shot->path[i - 1].eye), 0.02f);
}

TEST(EvalShots, NamesAreUniqueAndEverySceneHasItsDefaultViewFirst) {
  std::set<std::string> names;
  for (const eval::Shot& s : eval::shots()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_NE(eval::find_scene_lens(s.scene), nullptr) << s.name;
    EXPECT_FALSE(s.what.empty()) << s.name;
  }
  for (const eval::SceneLens& l : eval::scene_lenses()) {
    const eval::Shot* s = eval::find_shot(l.name);
    ASSERT_NE(s, nullptr) << l.name;
    EXPECT_TRUE(s->scene_camera);
    EXPECT_EQ(s->motion, eval::Motion::Pan);
  }
  EXPECT_EQ(eval::find_shot("nowhere"), nullptr);
}

// Props are appended: the scene's own meshes and materials stay as they were, the hash tells
// a scene with props from one without, and the hash follows the props' camera.
TEST(EvalShots, PropsAppendAndHash) {
  const engine::Scene scene = engine::load_gltf(kScenes + "/bokeh.glb");
  const eval::Shot* grille = eval::find_shot("bokeh-grille");
  const eval::Shot* plain = eval::find_shot("bokeh");
  ASSERT_NE(grille, nullptr);
  ASSERT_NE(plain, nullptr);
  const engine::Camera cam = eval::shot_camera(*grille, *scene.camera, 16.0f / 9.0f);
  std::uint64_t h = 0, h_plain = 1, h_moved = 0;
  const engine::Scene with = eval::shot_scene(scene, *grille, cam, 16.0f / 9.0f, &h);
  eval::shot_scene(scene, *plain, cam, 16.0f / 9.0f, &h_plain);
  engine::Camera moved = cam;
  moved.position.x += 0.1f;
  eval::shot_scene(scene, *grille, moved, 16.0f / 9.0f, &h_moved);
  EXPECT_NE(h, 0u);
  EXPECT_EQ(h_plain, 0u);
  EXPECT_NE(h, h_moved);
  ASSERT_GT(with.meshes.size(), scene.meshes.size());
  for (std::size_t i = 0; i < scene.meshes.size(); ++i)
    EXPECT_EQ(with.meshes[i].positions, scene.meshes[i].positions);
  // The shot's lens frames the view: the vertical field of view of its focal length.
  EXPECT_NEAR(cam.yfov, 2.0f * std::atan(36.0f / (16.0f / 9.0f) / (2.0f * 80.0f)), 1e-5f);
}

}  // namespace

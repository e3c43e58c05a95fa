// The evaluation's shots: named camera poses and lenses on the project scenes, each chosen to
// put the methods where they fail (a near occluder over a sharp subject, highlights cut by
// bars, highlights before and behind the focus near the frame's corners, a plane receding
// through the focus, thin wires in and out of focus, sky behind sharp silhouettes), one taken
// from the game's aim-down-sights script and one from its walk script. A shot may add a few
// small props (bars, beads of light, the game's iron sights) to its scene; they live here,
// not in the scene files, so the scenes' default views (and their golden hashes) stay as
// they are.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "base/lens.h"
#include "engine/scene.h"

namespace eval {

struct Pose {
  glm::vec3 eye{0.0f};
  glm::vec3 forward{0.0f, 0.0f, -1.0f};  // unit; the up is the world's +Y made orthogonal
};

// The game's view direction (game/src/player.cpp): yaw 0 looks down -Z, 90 down +X.
glm::vec3 direction_of_yaw_pitch(float yaw_deg, float pitch_deg);

// How the flicker score moves the camera over its frames.
enum class Motion {
  None,  // no flicker frames
  Pan,   // sideways a quarter pixel (at the focus distance) a frame
  Path,  // the shot's path, one pose a frame
};

struct Shot {
  std::string name;   // the scene's own name for its default view, else SCENE-WHAT
  std::string scene;  // NAME.glb in the scene folder
  std::string what;   // one line for the report: what the shot puts in front of the methods
  base::ThinLens lens;
  bool scene_camera = true;  // the scene's camera; else `pose`
  Pose pose;
  Motion motion = Motion::None;
  std::vector<Pose> path;  // Motion::Path: the frames' poses (the first is `pose`)
  // Appends the shot's props to the scene (null: none). `camera` is the shot's camera (and
  // `aspect` its image's width / height), for props placed in the frame (the iron sights).
  void (*props)(engine::Scene& scene, const engine::Camera& camera, float aspect) = nullptr;
};

// Every shot, the default order of --shots: per scene (teapots, bokeh, atrium, fence) its
// default view first.
std::span<const Shot> shots();
// nullptr when no shot has this name.
const Shot* find_shot(std::string_view name);
// The names, joined by `separator`.
std::string shot_names(std::string_view separator);

// The shot's camera: the scene's camera (`scene_camera`) or the pose, with the vertical field
// of view of the lens's focal length on its sensor at this aspect (width / height).
engine::Camera shot_camera(const Shot& shot, const engine::Camera& scene_camera, float aspect);
engine::Camera posed_camera(const engine::Camera& like, const Pose& pose);

// The scene with the shot's props added; *props_hash a hash of what they added (0: nothing),
// so a ground-truth cache keyed by the scene file can tell a scene with props from one
// without.
engine::Scene shot_scene(const engine::Scene& scene, const Shot& shot, const engine::Camera& camera,
                         float aspect, std::uint64_t* props_hash);

}  // namespace eval

// What dof render and dof truth share: the scene (first argument or --scene), the image
// size, and the camera (the scene's, or one from flags, with a field of view or a lens).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "args.h"
#include "engine/renderer.h"
#include "engine/scene.h"
#include "postfx/image.h"

namespace dofcli {

// Flags by help group, for a command to assemble around its own.
std::vector<Flag> scene_input_flags();  // --scene
std::vector<Flag> image_flags();        // --width --height --exposure
std::vector<Flag> camera_flags();       // --camera-* --fov-y --focal-length --sensor-width --znear

// Removes and returns a leading argument that is not a flag (the scene), else "".
std::string take_leading_scene(std::vector<std::string>& argv);

struct SceneView {
  std::string path;
  engine::Scene scene;
  engine::Camera camera;
  int width = 0, height = 0;
  double load_ms = 0;
};

// The scene path from the leading argument or --scene (UsageError when none or both).
std::string scene_path_of(const Args& args, const std::string& leading, const char* usage);
// Checks the size and camera flags (UsageError), loads the scene (RuntimeError naming the
// problem; one warning line each on stderr, prefixed by who) and builds the camera.
SceneView load_scene_view(const Args& args, const std::string& path, const char* who);

// The focal length that the CoC and the ground truth use: --focal-length when given,
// else the lens whose field of view on --sensor-width matches the camera's.
float lens_focal_length_mm(const Args& args, const SceneView& view);

// A pinhole camera's vertical field of view yfov (radians) on an image of this aspect (width /
// height), as a lens with the sensor spanning the image width: tan(horizontal fov / 2) =
// aspect tan(yfov / 2) = sensor / (2 f). Blender's glTF export writes yfov this way from its
// lens and sensor width (landscape, sensor fit Auto or Horizontal).
float focal_length_for_fov_mm(float sensor_width_mm, float aspect, float yfov);
float sensor_width_for_fov_mm(float focal_length_mm, float aspect, float yfov);

}  // namespace dofcli

#include "scene_view.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "engine/renderer.h"

namespace dofcli {
namespace {

constexpr float kPi = 3.14159265358979f;

glm::vec3 parse_vec3(const Args& args, const std::string& name) {
  const std::string text = args.text(name);
  std::vector<float> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    try {
      std::size_t used = 0;
      const float f = std::stof(part, &used);
      if (used != part.size() || !std::isfinite(f)) throw std::invalid_argument(part);
      v.push_back(f);
    } catch (const std::exception&) {
      throw UsageError("--" + name + " wants X,Y,Z in metres, not '" + text + "'");
    }
  }
  if (v.size() != 3)
    throw UsageError("--" + name + " wants three numbers X,Y,Z, not '" + text + "'");
  return {v[0], v[1], v[2]};
}

}  // namespace

std::vector<Flag> scene_input_flags() {
  return {{"scene", "FILE", "", "the glTF 2.0 scene (.gltf or .glb), if not given first", "Input"},
          {"allow-outside-paths", "", "",
           "let the scene's buffer and image URIs leave its folder ('..', absolute paths, file: "
           "URIs); refused by default",
           "Input"}};
}

std::vector<Flag> image_flags() {
  const std::string image = "Image";
  return {
      {"width", "PX", "1280", "image width, pixels (1..8192)", image},
      {"height", "PX", "720", "image height, pixels (1..8192)", image},
      {"exposure", "EV", "0", "scales every light (and the sky) by 2^EV", image},
  };
}

std::vector<Flag> camera_flags() {
  const std::string cam = "Camera and lens";
  return {
      {"camera-position", "X,Y,Z", "",
       "camera position, metres (with --camera-target); default: the scene's camera", cam},
      {"camera-target", "X,Y,Z", "", "point the camera looks at, metres", cam},
      {"camera-up", "X,Y,Z", "0,1,0", "up direction", cam},
      {"fov-y", "DEG", "", "vertical field of view, degrees; default: the scene camera's, else 50",
       cam},
      {"focal-length", "MM", "", "or a physical lens: focal length, mm (with --sensor-width)", cam},
      {"sensor-width", "MM", "36", "sensor width, mm (the height follows the image's aspect)", cam},
      {"znear", "M", "", "near clipping distance, metres; default: the scene camera's, else 0.05",
       cam},
  };
}

std::string take_leading_scene(std::vector<std::string>& argv) {
  if (argv.empty() || argv.front().empty() || argv.front()[0] == '-') return "";
  std::string scene = argv.front();
  argv.erase(argv.begin());
  return scene;
}

std::string scene_path_of(const Args& args, const std::string& leading, const char* usage) {
  if (args.has("scene")) {
    if (!leading.empty()) throw UsageError("two scenes given ('" + leading + "' and --scene)");
    return args.text("scene");
  }
  if (leading.empty()) throw UsageError(std::string("no scene given (") + usage + ")");
  return leading;
}

SceneView load_scene_view(const Args& args, const std::string& scene_path, const char* who) {
  SceneView view;
  view.path = scene_path;
  const int width = args.integer("width"), height = args.integer("height");
  if (width < 1 || width > 8192 || height < 1 || height > 8192)
    throw UsageError("--width and --height must be 1..8192");
  view.width = width;
  view.height = height;
  if (args.has("fov-y") && args.has("focal-length"))
    throw UsageError("give --fov-y or --focal-length, not both");
  if (args.has("camera-position") != args.has("camera-target"))
    throw UsageError("--camera-position and --camera-target go together");
  if (!std::filesystem::exists(scene_path))
    throw RuntimeError("cannot read scene '" + scene_path + "': no such file");

  const auto load_start = std::chrono::steady_clock::now();
  try {
    engine::LoadOptions load_options;
    load_options.allow_outside_paths = args.has("allow-outside-paths");
    view.scene = engine::load_gltf(scene_path, load_options);
  } catch (const engine::SceneError& e) {
    throw RuntimeError(e.what());
  }
  view.load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - load_start)
          .count();
  for (const std::string& w : view.scene.warnings)
    std::fprintf(stderr, "%s: warning: %s\n", who, w.c_str());

  engine::Camera& camera = view.camera;
  const engine::Scene& scene = view.scene;
  if (args.has("camera-position")) {
    const glm::vec3 pos = parse_vec3(args, "camera-position");
    const glm::vec3 target = parse_vec3(args, "camera-target");
    const glm::vec3 up = parse_vec3(args, "camera-up");
    if (glm::length(target - pos) < 1e-6f)
      throw UsageError("--camera-target equals --camera-position");
    if (glm::length(glm::cross(target - pos, up)) <
        1e-6f * glm::length(target - pos) * glm::length(up))
      throw UsageError("--camera-up is parallel to the view direction (or zero)");
    camera = engine::look_at(pos, target, up, 50.0f * kPi / 180.0f);
    if (scene.camera) {
      camera.znear = scene.camera->znear;
      camera.zfar = scene.camera->zfar;
    }
  } else if (scene.camera) {
    camera = *scene.camera;
  } else {
    throw UsageError("the scene has no camera: give --camera-position and --camera-target");
  }
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  if (args.has("fov-y")) {
    const float deg = args.number("fov-y");
    if (!(deg > 0.0f && deg < 179.0f))
      throw UsageError("--fov-y must be between 0 and 179 degrees");
    camera.yfov = deg * kPi / 180.0f;
  } else if (args.has("focal-length")) {
    const float f = args.number("focal-length"), sensor = args.number("sensor-width");
    if (!(f > 0.0f)) throw UsageError("--focal-length must be > 0 mm");
    if (!(sensor > 0.0f)) throw UsageError("--sensor-width must be > 0 mm");
    camera.yfov = 2.0f * std::atan(sensor / aspect / (2.0f * f));
  }
  if (args.has("znear")) {
    const float zn = args.number("znear");
    if (!(zn > 0.0f)) throw UsageError("--znear must be > 0 m");
    camera.znear = zn;
  }

  return view;
}

float lens_focal_length_mm(const Args& args, const SceneView& view) {
  if (args.has("focal-length")) return args.number("focal-length");
  const float aspect = static_cast<float>(view.width) / static_cast<float>(view.height);
  return focal_length_for_fov_mm(args.number("sensor-width"), aspect, view.camera.yfov);
}

float focal_length_for_fov_mm(float sensor_width_mm, float aspect, float yfov) {
  return sensor_width_mm / aspect / 2.0f / std::tan(0.5f * yfov);
}

float sensor_width_for_fov_mm(float focal_length_mm, float aspect, float yfov) {
  return focal_length_mm * aspect * 2.0f * std::tan(0.5f * yfov);
}

}  // namespace dofcli

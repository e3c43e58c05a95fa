// Fuzz target: engine::load_gltf on one file, .glb when the bytes start with the GLB magic,
// else .gltf (JSON; images and buffers as data URIs, or files beside it that the scratch folder
// does not have). A SceneError is the expected answer to a bad file; anything else (a crash,
// a sanitizer report, another exception) is a finding.
#include <cstdint>
#include <cstring>

#include "engine/scene.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const auto path = fuzz::write_input(glb ? "in.glb" : "in.gltf", data, size);
  try {
    const engine::Scene scene = engine::load_gltf(path.string());
    (void)scene.triangle_count();
  } catch (const engine::SceneError&) {
  }
  return 0;
}

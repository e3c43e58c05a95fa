// Bit-exact guard for refactors: every method and preset, on every target this machine runs and
// at 1 and 3 threads, on a generated frame and on the four project scenes, must hash to the value
// stored in tests/data/golden_dof_hashes.txt. The stored hashes were made by the code before the
// method modules existed, so a structural change that alters a single output bit fails here.
// A change that means to alter the output regenerates the file (and says so in its commit), from
// a Release build:
//   BOKEH_GOLDEN_WRITE=tests/data/golden_dof_hashes.txt build/release/tests/golden_tests
// The build is compiled with -ffp-contract=off, so a Debug build gives the same bits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/renderer.h"
#include "engine/scene.h"
#include "golden_presets.h"
#include "postfx/dof.h"

namespace {

using postfx::ConstImageView;
using postfx::ConstRgbView;

struct Frame {
  std::string name;
  postfx::RgbImage color;
  postfx::Plane depth;
  postfx::ThinLens lens;
};

// Random HDR colour with highlights over a depth that sweeps near to far with steps, so every
// CoC sign, the clamp and the sky appear.
Frame generated_frame(const char* name = "generated",
                      postfx::ThinLens lens = {50.0f, 1.4f, 3.0f, 36.0f}) {
  const int w = 160, h = 96;
  Frame f{name, postfx::RgbImage(w, h), postfx::Plane(w, h), lens};
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float d = 0.6f + 12.0f * static_cast<float>(x) / w;
      if ((x / 23 + y / 17) % 3 == 0) d = 1.2f;
      if (y < 8) d = std::numeric_limits<float>::infinity();
      f.depth.at(x, y) = d;
      for (int ch = 0; ch < 3; ++ch) {
        float v = 0.05f + u(rng);
        if (u(rng) < 0.01f) v = 30.0f * u(rng);
        f.color.c[ch].at(x, y) = v;
      }
    }
  return f;
}

[[maybe_unused]] Frame scene_frame(const char* name, float focal_mm, float f_number,
                                   float focus_m) {
  const int w = 192, h = 108;
  const engine::Scene scene = engine::load_gltf(std::string(BOKEH_SCENE_DIR) + "/" + name + ".glb");
  engine::Camera camera = *scene.camera;
  camera.yfov = 2.0f * std::atan(36.0f / (static_cast<float>(w) / h) / (2.0f * focal_mm));
  engine::RenderSettings rs;
  rs.width = w;
  rs.height = h;
  engine::Renderer renderer(scene, 1);
  engine::Frame frame;
  renderer.render(camera, rs, frame);
  Frame f{name, postfx::RgbImage(w, h), postfx::Plane(w, h), {focal_mm, f_number, focus_m, 36.0f}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int ch = 0; ch < 3; ++ch)
        f.color.c[ch].at(x, y) = frame.plane(ch)[static_cast<std::size_t>(y) * frame.stride() + x];
      f.depth.at(x, y) = frame.plane(3)[static_cast<std::size_t>(y) * frame.stride() + x];
    }
  return f;
}

const std::vector<Frame>& frames() {
  static const std::vector<Frame> all = [] {
    std::vector<Frame> v;
    v.push_back(generated_frame());
    // The same with discs up to the clamp (29 px at infinity): the blurs past a few pixels,
    // such as the layered gather's rings, which the frames above barely reach.
    v.push_back(generated_frame("generated-wide", {85.0f, 1.2f, 1.0f, 36.0f}));
#ifdef NDEBUG
    // The scenes' frames come from the renderer, whose teapots frame is not the same to the
    // bit at -O0 as at -O2 (this test found it; not yet explained): the Debug (sanitizer)
    // build checks the generated frame only, the Release build everything.
    v.push_back(scene_frame("teapots", 35.0f, 1.4f, 4.0f));
    v.push_back(scene_frame("bokeh", 80.0f, 1.8f, 2.35f));
    v.push_back(scene_frame("atrium", 24.0f, 1.4f, 3.0f));
    v.push_back(scene_frame("fence", 35.0f, 1.4f, 5.0f));
#endif
    return v;
  }();
  return all;
}

// FNV-1a over the output floats' bits, channel by channel, row by row.
std::uint64_t hash_of(const postfx::RgbImage& img) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& p : img.c)
    for (int y = 0; y < p.height(); ++y)
      for (int x = 0; x < p.width(); ++x) {
        std::uint32_t bits;
        const float v = p.at(x, y);
        std::memcpy(&bits, &v, 4);
        for (int b = 0; b < 4; ++b) {
          h ^= (bits >> (8 * b)) & 0xffu;
          h *= 1099511628211ull;
        }
      }
  return h;
}

std::string key(const std::string& frame, const std::string& preset, postfx::Target t) {
  return frame + " " + preset + " " + postfx::to_string(t);
}

std::map<std::string, std::string> stored_hashes() {
  std::map<std::string, std::string> out;
  std::ifstream in(BOKEH_GOLDEN_FILE);
  std::string f, p, t, h;
  while (in >> f >> p >> t >> h) out[f + " " + p + " " + t] = h;
  return out;
}

TEST(Golden, EveryMethodPresetTargetAndThreadCountMatchesTheStoredOutput) {
  const char* write_to = std::getenv("BOKEH_GOLDEN_WRITE");
  const std::map<std::string, std::string> stored = stored_hashes();
  if (!write_to) {
    ASSERT_FALSE(stored.empty()) << "no hashes in " << BOKEH_GOLDEN_FILE;
  }
  std::ostringstream written;
  int compared = 0;
  for (const Frame& f : frames()) {
    const ConstRgbView color = f.color.view();
    for (const golden::Preset& preset : golden::presets()) {
      for (postfx::Target t : postfx::available_targets()) {
        std::string first;
        for (int threads : {1, 3}) {
          postfx::DofSettings s = preset.settings;
          s.coc.lens = f.lens;
          s.coc.max_coc_px = 40.0f;
          s.target = t;
          s.threads = threads;
          postfx::DepthOfField dof(s);
          postfx::RgbImage out(f.color.width(), f.color.height());
          dof.apply(color, f.depth.view(), out.view());
          std::ostringstream hex;
          hex << std::hex << hash_of(out);
          if (threads == 1) {
            first = hex.str();
            written << key(f.name, preset.name, t) << " " << first << "\n";
          }
          EXPECT_EQ(hex.str(), first) << key(f.name, preset.name, t) << ": thread count changed it";
          if (write_to) continue;
          const auto it = stored.find(key(f.name, preset.name, t));
          if (it == stored.end()) {
            ADD_FAILURE() << "no stored hash for " << key(f.name, preset.name, t);
            continue;
          }
          EXPECT_EQ(hex.str(), it->second)
              << key(f.name, preset.name, t) << ", " << threads << " threads";
          ++compared;
        }
      }
    }
  }
  if (write_to) {
    std::ofstream(write_to) << written.str();
    GTEST_SKIP() << "wrote " << write_to;
  }
  EXPECT_GT(compared, 0);
}

}  // namespace

// dof apply on multilayer EXRs as Blender writes them (<view layer>.<pass>.<channel>, all in one
// part or a part per pass): the colour and depth channels found by name or refused with the
// file's channels listed, and the lens from a glTF camera (--camera) or Blender's Lens metadata.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "cli_test_helpers.h"

namespace fs = std::filesystem;
using clitest::RunResult;

namespace {

constexpr int kW = 48, kH = 32;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kBlenderSky = 1e10f;  // Cycles' Z where the camera sees the background

// Sky on top, then 1.5 m, 5 m and 20 m columns; `sky` is what the sky's depth is written as.
std::vector<float> depth_plane(float sky) {
  std::vector<float> px;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      px.push_back(y < 6 ? sky : x < kW / 3 ? 1.5f : x < 2 * kW / 3 ? 5.0f : 20.0f);
  return px;
}

// Interleaved colour with `channels` channels (3: RGB, 4: RGBA with A = 1); `tint` makes the
// layers of one file differ, so taking the wrong one shows in the output.
std::vector<float> color_pixels(float tint, int channels) {
  std::vector<float> px;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool light = x == 40 && y == 3;
      px.push_back(light ? 50.0f : tint * 2.0f * x / kW);
      px.push_back(light ? 50.0f : static_cast<float>(y) / kH);
      px.push_back(light ? 50.0f : ((x / 4 + y / 4) % 2 ? 0.8f : 0.1f) * tint);
      if (channels == 4) px.push_back(1.0f);
    }
  return px;
}

// One Blender pass: "ViewLayer.Combined" with channels R, G, B, A, interleaved pixels.
struct Pass {
  std::string prefix;
  std::vector<std::string> channels;
  std::vector<float> pixels;
};

Pass combined(const std::string& layer, float tint) {
  return {layer + ".Combined", {"R", "G", "B", "A"}, color_pixels(tint, 4)};
}
Pass depth_pass(const std::string& layer) {
  return {layer + ".Depth", {"Z"}, depth_plane(kBlenderSky)};
}
Pass normal_pass(const std::string& layer) {  // Z < 0 somewhere: not a depth
  std::vector<float> px;
  for (int i = 0; i < kW * kH; ++i) px.insert(px.end(), {0.3f, 0.5f, -0.8f + 0.001f * (i % 7)});
  return {layer + ".Normal", {"X", "Y", "Z"}, px};
}
Pass diffuse_color_pass(const std::string& layer) {  // another RGB pass, not the image
  return {layer + ".DiffCol", {"R", "G", "B"}, color_pixels(0.25f, 3)};
}

struct Attribute {
  std::string name, value;
};
// What a Blender multilayer EXR carries in its header (the Lens field only with its Metadata
// option on).
const std::vector<Attribute> kBlenderHeader = {
    {"BlenderMultiChannel", "Blender V2.55.1 and newer"}};

OIIO::ImageSpec pass_spec(const std::vector<std::string>& names,
                          const std::vector<Attribute>& attributes) {
  OIIO::ImageSpec spec(kW, kH, static_cast<int>(names.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = names;
  spec.alpha_channel = -1;
  spec.z_channel = -1;
  for (const Attribute& a : attributes) spec.attribute(a.name, a.value);
  return spec;
}

std::vector<std::string> full_names(const Pass& p) {
  std::vector<std::string> names;
  for (const std::string& c : p.channels) names.push_back(p.prefix + "." + c);
  return names;
}

// All passes in one part, channel names <layer>.<pass>.<channel>, as Blender's single-part
// multilayer EXR.
void write_single_part(const std::string& path, const std::vector<Pass>& passes,
                       const std::vector<Attribute>& attributes = kBlenderHeader) {
  std::vector<std::string> names;
  for (const Pass& p : passes)
    for (const std::string& n : full_names(p)) names.push_back(n);
  std::vector<float> px;
  for (int i = 0; i < kW * kH; ++i)
    for (const Pass& p : passes) {
      const std::size_t n = p.channels.size();
      px.insert(px.end(), p.pixels.begin() + i * n, p.pixels.begin() + (i + 1) * n);
    }
  auto out = OIIO::ImageOutput::create(path);
  const OIIO::ImageSpec spec = pass_spec(names, attributes);
  ASSERT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) &&
              out->close())
      << OIIO::geterror();
}

// A part per pass, named after it, each holding the full channel names, as Blender's multi-part
// multilayer EXR (the header attributes in the first part); or, short_names, the bare channel
// names (R, G, B in part "rgba"), as other tools write them.
void write_multi_part(const std::string& path, const std::vector<Pass>& passes,
                      bool short_names = false) {
  std::vector<OIIO::ImageSpec> specs;
  for (const Pass& p : passes) {
    specs.push_back(pass_spec(short_names ? p.channels : full_names(p),
                              specs.empty() ? kBlenderHeader : std::vector<Attribute>{}));
    specs.back().attribute("oiio:subimagename", p.prefix);
  }
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->supports("multiimage")) << OIIO::geterror();
  ASSERT_TRUE(out->open(path, static_cast<int>(specs.size()), specs.data())) << out->geterror();
  for (std::size_t i = 0; i < passes.size(); ++i) {
    if (i > 0) {
      ASSERT_TRUE(out->open(path, specs[i], OIIO::ImageOutput::AppendSubimage));
    }
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, passes[i].pixels.data()))
        << out->geterror();
  }
  ASSERT_TRUE(out->close()) << out->geterror();
}

float max_difference(const clitest::Image& a, const clitest::Image& b) {
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  float worst = 0;
  for (std::size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i)
    worst = std::max(worst, std::abs(a.pixels[i] - b.pixels[i]));
  return worst;
}

// The lens of these tests: a long lens wide open, focused near, so the blur is many pixels wide.
const std::vector<std::string> kLens = {"--f-number", "1.4", "--focus", "1.5"};

class CliBlender : public ::testing::Test {
 protected:
  // The plain colour + depth pair a Blender file's view layer holds (sky as +inf).
  void write_plain_pair(float tint) {
    clitest::write_exr(plain_color, kW, kH, {"R", "G", "B"}, color_pixels(tint, 3));
    clitest::write_exr(plain_depth, kW, kH, {"Z"}, depth_plane(kInf));
  }

  RunResult apply(const std::string& color, const std::string& depth, const std::string& out,
                  std::vector<std::string> extra) {
    std::vector<std::string> a{"apply", "--color", color, "--depth", depth, "--out", out};
    a.insert(a.end(), extra.begin(), extra.end());
    return clitest::run_dof(a);
  }

  // The output of `dof apply` on the plain pair with these flags.
  clitest::Image plain_result(std::vector<std::string> extra) {
    const std::string out = dir / "plain_out.exr";
    const RunResult r = apply(plain_color, plain_depth, out, extra);
    EXPECT_EQ(r.status, 0) << r.err;
    clitest::Image img = clitest::read_image(out);
    fs::remove(out);
    return img;
  }

  // Fails with status 1, one error line holding every one of `mentions`, nothing written.
  void expect_refused(const std::vector<std::string>& args,
                      const std::vector<std::string>& mentions, int status = 1) {
    const std::vector<std::string> before = dir.list();
    const RunResult r = clitest::run_dof(args);
    EXPECT_EQ(r.status, status) << r.err;
    EXPECT_EQ(r.err.rfind("dof apply: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const std::string& m : mentions)
      EXPECT_NE(r.err.find(m), std::string::npos) << m << " not in: " << r.err;
    EXPECT_EQ(dir.list(), before);
  }

  clitest::TempDir dir;
  const std::string plain_color = dir / "color.exr", plain_depth = dir / "depth.exr";
  const std::string frame = dir / "frame.exr", out = dir / "out.exr";
};

// A frame with Composite, the view layer's Combined, Depth, Normal and a diffuse colour pass.
std::vector<Pass> blender_frame() {
  return {combined("Composite", 0.5f), combined("ViewLayer", 1.0f), depth_pass("ViewLayer"),
          normal_pass("ViewLayer"), diffuse_color_pass("ViewLayer")};
}

TEST_F(CliBlender, SinglePartMultilayerGivesThePlainPairsResult) {
  write_single_part(frame, blender_frame());
  write_plain_pair(1.0f);
  const RunResult r =
      apply(frame, frame, out, {"--focal-length", "100", "--f-number", "1.4", "--focus", "1.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("ViewLayer.Combined.{R,G,B}"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("depth channel ViewLayer.Depth.Z"), std::string::npos) << r.out;
  // The sky's 1e10 m became +inf, as the plain pair has it: the same image to the bit.
  EXPECT_NE(r.out.find(std::to_string(kW * 6) + " depths >= 1e10 m"), std::string::npos) << r.out;
  const clitest::Image expected =
      plain_result({"--focal-length", "100", "--f-number", "1.4", "--focus", "1.5"});
  EXPECT_EQ(clitest::read_image(out).pixels, expected.pixels);
}

TEST_F(CliBlender, MultiPartMultilayerGivesThePlainPairsResult) {
  write_multi_part(frame, blender_frame());
  {
    auto in = OIIO::ImageInput::open(frame);
    ASSERT_TRUE(in);
    ASSERT_TRUE(in->seek_subimage(4, 0)) << "not a file of five parts";
  }
  write_plain_pair(1.0f);
  const RunResult r =
      apply(frame, frame, out, {"--focal-length", "100", "--f-number", "1.4", "--focus", "1.5"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("depth channel ViewLayer.Depth.Z"), std::string::npos) << r.out;
  const clitest::Image expected =
      plain_result({"--focal-length", "100", "--f-number", "1.4", "--focus", "1.5"});
  EXPECT_EQ(clitest::read_image(out).pixels, expected.pixels);
}

TEST_F(CliBlender, PartNamesQualifyBareChannelNames) {
  write_multi_part(
      frame,
      {{"rgba", {"R", "G", "B", "A"}, color_pixels(1.0f, 4)}, {"depth", {"Z"}, depth_plane(kInf)}},
      true);
  write_plain_pair(1.0f);
  const RunResult r = apply(frame, frame, out, kLens);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("rgba.{R,G,B}"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("depth channel depth.Z"), std::string::npos) << r.out;
  EXPECT_EQ(clitest::read_image(out).pixels, plain_result(kLens).pixels);
}

TEST_F(CliBlender, ColorLayerCanBeNamed) {
  write_single_part(frame, blender_frame());
  write_plain_pair(0.5f);  // Composite's tint
  const RunResult r = apply(frame + ":Composite.Combined", frame, out, kLens);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Composite.Combined.{R,G,B}"), std::string::npos) << r.out;
  EXPECT_EQ(clitest::read_image(out).pixels, plain_result(kLens).pixels);
  expect_refused(
      {"apply", "--color", frame + ":ViewLayer.Normal", "--depth", frame, "--out", out},
      {"no layer 'ViewLayer.Normal' with R, G and B", "ViewLayer.Combined", "ViewLayer.Normal.X"});
}

TEST_F(CliBlender, DepthThatCannotBeIdentifiedIsRefusedListingTheChannels) {
  // A render without the Z pass: the old rule took ViewLayer.Combined.R as the depth.
  write_single_part(frame, {combined("ViewLayer", 1.0f), normal_pass("ViewLayer")});
  expect_refused({"apply", "--color", frame, "--depth", frame, "--out", out},
                 {"cannot tell which channel", "ViewLayer.Combined.R", "ViewLayer.Combined.A",
                  "ViewLayer.Normal.X", "ViewLayer.Normal.Z", "--depth FILE:CHANNEL"});
  // Nor is a plain colour image's R a depth.
  write_plain_pair(1.0f);
  expect_refused({"apply", "--color", plain_color, "--depth", plain_color, "--out", out},
                 {"cannot tell which channel", "R, G, B"});
  // A file of one channel is still its depth, whatever the channel's name.
  const std::string single = dir / "single.exr";
  clitest::write_exr(single, kW, kH, {"Y"}, depth_plane(kInf));
  const RunResult r = apply(plain_color, single, out, kLens);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(clitest::read_image(out).pixels, plain_result(kLens).pixels);
}

TEST_F(CliBlender, SeveralViewLayersAreRefusedUntilOneIsPicked) {
  write_single_part(
      frame, {combined("Fg", 1.0f), depth_pass("Fg"), combined("Bg", 0.5f), depth_pass("Bg")});
  expect_refused({"apply", "--color", frame, "--depth", frame, "--out", out},
                 {"several depth channels", "Fg.Depth.Z", "Bg.Depth.Z", "--layer"});
  expect_refused({"apply", "--color", frame, "--depth", frame, "--out", out, "--layer", "Mid"},
                 {"no depth in layer 'Mid'", "Fg.Depth.Z", "Bg.Depth.Z"});
  // --layer takes both from Bg; naming Bg's depth channel takes Bg's colour with it.
  write_plain_pair(0.5f);
  const clitest::Image expected = plain_result(kLens);
  for (const std::vector<std::string>& pick :
       {std::vector<std::string>{frame, frame, "--layer", "Bg"},
        std::vector<std::string>{frame, frame + ":Bg.Depth.Z"}}) {
    std::vector<std::string> extra(pick.begin() + 2, pick.end());
    extra.insert(extra.end(), kLens.begin(), kLens.end());
    const RunResult r = apply(pick[0], pick[1], out, extra);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("Bg.Combined.{R,G,B}"), std::string::npos) << r.out;
    EXPECT_EQ(clitest::read_image(out).pixels, expected.pixels);
    fs::remove(out);
  }
}

// A glTF scene holding one perspective camera.
void write_camera_scene(const std::string& path, double yfov, double aspect) {
  char json[512];
  std::snprintf(json, sizeof json,
                R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],)"
                R"( "nodes": [{"name": "Camera", "camera": 0}], "cameras": [{"name": "Camera",)"
                R"( "type": "perspective", "perspective": {"yfov": %.9g, "aspectRatio": %.9g,)"
                R"( "znear": 0.1, "zfar": 100}}]})",
                yfov, aspect);
  clitest::write_text(path, json);
}

// The vertical field of view of focal length f on a sensor this wide spanning this image.
double yfov_of(double focal_length_mm, double sensor_width_mm) {
  const double aspect = static_cast<double>(kW) / kH;
  return 2.0 * std::atan(sensor_width_mm / (2.0 * focal_length_mm * aspect));
}

TEST_F(CliBlender, CameraGivesTheLensOfItsFieldOfView) {
  const std::string scene = dir / "scene.gltf";
  write_camera_scene(scene, yfov_of(100, 36), static_cast<double>(kW) / kH);
  write_plain_pair(1.0f);
  // Only the aperture and the focus as flags: 100 mm from the field of view on 36 mm.
  std::vector<std::string> with_camera = kLens;
  with_camera.insert(with_camera.end(), {"--camera", scene});
  const RunResult r = apply(plain_color, plain_depth, out, with_camera);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("field of view of camera 'Camera'"), std::string::npos) << r.out;
  const clitest::Image got = clitest::read_image(out);
  std::vector<std::string> explicit_lens = kLens;
  explicit_lens.insert(explicit_lens.end(), {"--focal-length", "100", "--sensor-width", "36"});
  EXPECT_LT(max_difference(got, plain_result(explicit_lens)), 1e-4f);
  EXPECT_GT(max_difference(got, plain_result(kLens)), 0.05f) << "50 mm blurs the same";
  fs::remove(out);

  // A sensor width given: the focal length follows (36 -> 24 mm: 66.67 mm), and the other way.
  for (const auto& [given, expected] :
       {std::pair<std::vector<std::string>, std::vector<std::string>>{
            {"--sensor-width", "24"}, {"--focal-length", "66.6666667", "--sensor-width", "24"}},
        {{"--focal-length", "50"}, {"--focal-length", "50", "--sensor-width", "18"}}}) {
    std::vector<std::string> a = with_camera, b = kLens;
    a.insert(a.end(), given.begin(), given.end());
    b.insert(b.end(), expected.begin(), expected.end());
    const RunResult rr = apply(plain_color, plain_depth, out, a);
    ASSERT_EQ(rr.status, 0) << rr.err;
    EXPECT_LT(max_difference(clitest::read_image(out), plain_result(b)), 1e-4f) << given[0];
    fs::remove(out);
  }
}

TEST_F(CliBlender, CameraOfAnotherAspectOrNoneIsRefused) {
  write_plain_pair(1.0f);
  const std::string square = dir / "square.gltf";
  write_camera_scene(square, 0.5, 1.0);
  expect_refused(
      {"apply", "--color", plain_color, "--depth", plain_depth, "--out", out, "--camera", square},
      {"camera 'Camera'", "aspect ratio 1,", "48x32", "not the camera"});
  const std::string empty = dir / "empty.gltf";
  clitest::write_text(empty, R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": []}]})");
  expect_refused(
      {"apply", "--color", plain_color, "--depth", plain_depth, "--out", out, "--camera", empty},
      {"no perspective camera"});
  expect_refused({"apply", "--color", plain_color, "--depth", plain_depth, "--out", out, "--camera",
                  square, "--focal-length", "50", "--sensor-width", "36"},
                 {"not both"}, 2);
}

TEST_F(CliBlender, BlenderLensMetadataGivesTheFocalLength) {
  std::vector<Attribute> header = kBlenderHeader;
  header.push_back({"Lens", "100.00"});
  write_single_part(frame, {combined("ViewLayer", 1.0f), depth_pass("ViewLayer")}, header);
  write_plain_pair(1.0f);
  std::vector<std::string> explicit_lens = kLens;
  explicit_lens.insert(explicit_lens.end(), {"--focal-length", "100"});
  RunResult r = apply(frame, frame, out, kLens);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("focal length from the EXR's Lens metadata"), std::string::npos) << r.out;
  EXPECT_EQ(clitest::read_image(out).pixels, plain_result(explicit_lens).pixels);
  fs::remove(out);

  // With the camera: 100 mm from the metadata, the sensor (24 mm) from the field of view.
  const std::string scene = dir / "scene.gltf";
  write_camera_scene(scene, yfov_of(100, 24), static_cast<double>(kW) / kH);
  std::vector<std::string> with_camera = kLens;
  with_camera.insert(with_camera.end(), {"--camera", scene});
  r = apply(frame, frame, out, with_camera);
  ASSERT_EQ(r.status, 0) << r.err;
  explicit_lens.insert(explicit_lens.end(), {"--sensor-width", "24"});
  EXPECT_LT(max_difference(clitest::read_image(out), plain_result(explicit_lens)), 1e-4f);
  fs::remove(out);

  // A "Lens" attribute in a file Blender did not write is not taken for a focal length.
  write_single_part(frame, {combined("ViewLayer", 1.0f), depth_pass("ViewLayer")},
                    {{"Lens", "100.00"}});
  r = apply(frame, frame, out, kLens);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(clitest::read_image(out).pixels, plain_result(kLens).pixels);
}

}  // namespace

// dof render: a generated scene to EXR (colour + depth channel Z) that dof apply reads,
// and its bad-input cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_test_helpers.h"
#include "postfx/methods.h"

namespace {

const std::string kTeapots = std::string(BOKEH_SCENE_DIR) + "/teapots.glb";

void expect_failure(const std::vector<std::string>& args, int status,
                    const std::vector<std::string>& words, const std::string& must_not_exist) {
  const clitest::RunResult r = clitest::run_dof(args);
  EXPECT_EQ(r.status, status) << r.err;
  for (const std::string& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(must_not_exist));
}

TEST(CliRender, RendersSceneCameraToExrThatApplyReads) {
  clitest::TempDir dir;
  const std::string out = dir / "frame.exr";
  const clitest::RunResult r =
      clitest::run_dof({"render", kTeapots, "--out", out, "--width", "160", "--height", "90"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("raster"), std::string::npos) << r.out;
  const clitest::Image img = clitest::read_image(out);
  ASSERT_EQ(img.width, 160);
  ASSERT_EQ(img.height, 90);
  ASSERT_EQ(img.names, (std::vector<std::string>{"R", "G", "B", "Z"}));
  // Sky at the top (depth +inf), floor at the bottom at a few metres, lit colour > 0.
  EXPECT_TRUE(std::isinf(img.at(80, 0, 3)));
  const float floor_depth = img.at(80, 89, 3);
  EXPECT_GT(floor_depth, 0.5f);
  EXPECT_LT(floor_depth, 5.0f);
  EXPECT_GT(img.at(80, 89, 0) + img.at(80, 89, 1) + img.at(80, 89, 2), 0.0f);

  const std::string blurred = dir / "blurred.exr";
  const clitest::RunResult a =
      clitest::run_dof({"apply", "--color", out, "--depth", out, "--out", blurred, "--focus", "4"});
  EXPECT_EQ(a.status, 0) << a.err;
  EXPECT_TRUE(std::filesystem::exists(blurred));
}

TEST(CliRender, CameraFromFlagsAndSeparateDepth) {
  clitest::TempDir dir;
  const std::string out = dir / "c.png", depth = dir / "d.exr";
  const clitest::RunResult r =
      clitest::run_dof({"render", kTeapots, "--out", out, "--depth-out", depth, "--width", "64",
                        "--height", "48", "--camera-position", "0,10,0.01", "--camera-target",
                        "0,0,0", "--focal-length", "50", "--shading", "unlit"});
  ASSERT_EQ(r.status, 0) << r.err;
  const clitest::Image d = clitest::read_image(depth);
  // Looking straight down from 10 m onto the floor: depth 10 at the centre.
  EXPECT_NEAR(d.at(32, 24, 0), 10.0f, 0.05f);
  EXPECT_EQ(clitest::read_image(out).width, 64);
}

// The CoC debug view: looking straight down at the floor 10 m below, a lens focused at
// 10 m shows it in focus (green), one focused at 2 m shows it behind the focus (red).
TEST(CliRender, CocView) {
  clitest::TempDir dir;
  for (const char* focus : {"10", "2"}) {
    const std::string out = dir / (std::string("coc") + focus + ".exr");
    const clitest::RunResult r = clitest::run_dof(
        {"render",          kTeapots, "--out",          out,   "--width",           "480",
         "--height",        "320",    "--shading",      "coc", "--camera-position", "0,10,0.01",
         "--camera-target", "0,0,0",  "--focal-length", "50",  "--f-number",        "2",
         "--focus",         focus});
    ASSERT_EQ(r.status, 0) << r.err;
    const clitest::Image img = clitest::read_image(out);
    ASSERT_EQ(img.width, 480);
    ASSERT_EQ(img.height, 320);
    const bool in_focus = std::string(focus) == "10";
    EXPECT_EQ(img.at(240, 160, 1), in_focus ? 1.0f : 0.0f) << focus;
    EXPECT_EQ(img.at(240, 160, 0) > 0.0f, !in_focus) << focus;
    EXPECT_EQ(img.at(240, 160, 2), 0.0f) << focus;
  }
}

// dof truth: a small ground truth, then the same again from the cache, byte for byte.
TEST(CliTruth, RendersThenServesTheCache) {
  clitest::TempDir dir;
  const std::vector<std::string> args = {
      "truth", kTeapots,  "--width", "64",         "--height", "36",          "--samples",
      "16",    "--focus", "4",       "--f-number", "1.4",      "--cache-dir", dir / "cache"};
  std::vector<std::string> first = args, second = args;
  first.insert(first.end(), {"--out", dir / "a.exr"});
  second.insert(second.end(), {"--out", dir / "b.exr"});
  const clitest::RunResult r1 = clitest::run_dof(first);
  ASSERT_EQ(r1.status, 0) << r1.err;
  EXPECT_EQ(r1.out.find("cache"), std::string::npos) << r1.out;
  const clitest::RunResult r2 = clitest::run_dof(second);
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_NE(r2.out.find("from the cache"), std::string::npos) << r2.out;
  EXPECT_EQ(clitest::read_text(dir / "a.exr"), clitest::read_text(dir / "b.exr"));
  const clitest::Image img = clitest::read_image(dir / "a.exr");
  ASSERT_EQ(img.names, (std::vector<std::string>{"R", "G", "B", "Z"}));
  // A different lens is a different result, not the cached one.
  std::vector<std::string> third = args;
  third[third.size() - 3] = "2.8";
  third.insert(third.end(), {"--out", dir / "c.exr"});
  const clitest::RunResult r3 = clitest::run_dof(third);
  ASSERT_EQ(r3.status, 0) << r3.err;
  EXPECT_EQ(r3.out.find("from the cache"), std::string::npos) << r3.out;
}

TEST(CliTruth, BadLens) {
  clitest::TempDir dir;
  expect_failure(
      {"truth", kTeapots, "--out", dir / "o.exr", "--focal-length", "50", "--focus", "0.04"}, 2,
      {"--focus"}, dir / "o.exr");
  expect_failure({"truth", kTeapots, "--out", dir / "o.exr", "--f-number", "0"}, 2, {"--f-number"},
                 dir / "o.exr");
  expect_failure({"truth", kTeapots, "--out", dir / "o.exr", "--samples", "0"}, 2, {"--samples"},
                 dir / "o.exr");
}

// dof eval on one small scene: every preset scored; CSV, JSON, both charts, the report with
// its tables and the gallery written.
TEST(CliEval, ScoresEveryPresetAndWritesTheChart) {
  clitest::TempDir dir;
  const clitest::RunResult r = clitest::run_dof({"eval",
                                                 "--shots",
                                                 "teapots",
                                                 "--scene-dir",
                                                 std::string(BOKEH_SCENE_DIR),
                                                 "--width",
                                                 "64",
                                                 "--height",
                                                 "36",
                                                 "--samples",
                                                 "4",
                                                 "--runs",
                                                 "1",
                                                 "--temporal-frames",
                                                 "2",
                                                 "--temporal-samples",
                                                 "4",
                                                 "--no-cache",
                                                 "--out-dir",
                                                 dir / "eval"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("best under 10 ms"), std::string::npos) << r.out;
  const std::string csv = clitest::read_text(dir / "eval/eval.csv");
  std::size_t presets = 0;
  for (const postfx::MethodInfo* m : postfx::methods()) presets += m->presets.size();
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), 1 + presets)
      << csv;  // header + a row per preset
  EXPECT_NE(csv.find("teapots,circular2,"), std::string::npos);
  EXPECT_NE(clitest::read_text(dir / "eval/chart_psnr.svg").find("<polyline"), std::string::npos);
  EXPECT_NE(clitest::read_text(dir / "eval/chart_ssim.svg").find("<polyline"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "eval/chart_psnr.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "eval/gallery/teapots/circular2_error.png"));
  const std::string report = clitest::read_text(dir / "eval/report.md");
  for (const char* table : {"## Shots", "## Per shot", "## B.1", "## B.2", "## B.3", "flicker"})
    EXPECT_NE(report.find(table), std::string::npos) << table;
  const clitest::RunResult bad = clitest::run_dof({"eval", "--scenes", "nowhere"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("nowhere"), std::string::npos);
  const clitest::RunResult bad_shot = clitest::run_dof({"eval", "--shots", "teapots-nowhere"});
  EXPECT_EQ(bad_shot.status, 2);
  EXPECT_NE(bad_shot.err.find("teapots-nowhere"), std::string::npos);
}

TEST(CliRender, MissingScene) {
  clitest::TempDir dir;
  expect_failure({"render", dir / "none.glb", "--out", dir / "o.exr"}, 1, {"none.glb"},
                 dir / "o.exr");
}

TEST(CliRender, CorruptScene) {
  clitest::TempDir dir;
  const std::string bad = dir / "bad.gltf";
  clitest::write_text(bad, "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
  expect_failure({"render", bad, "--out", dir / "o.exr"}, 1, {"bad.gltf"}, dir / "o.exr");
}

TEST(CliRender, BadFlags) {
  clitest::TempDir dir;
  const std::string out = dir / "o.exr";
  expect_failure({"render", kTeapots, "--out", out, "--shading", "shiny"}, 2, {"--shading"}, out);
  expect_failure({"render", kTeapots, "--out", out, "--camera-position", "1,2,3"}, 2,
                 {"--camera-target"}, out);
  expect_failure(
      {"render", kTeapots, "--out", out, "--camera-position", "1,2", "--camera-target", "0,0,0"}, 2,
      {"X,Y,Z"}, out);
  expect_failure({"render", kTeapots, "--out", out, "--width", "0"}, 2, {"--width"}, out);
  expect_failure({"render", kTeapots, "--out", out, "--fov-y", "40", "--focal-length", "50"}, 2,
                 {"--fov-y"}, out);
  expect_failure({"render", "--out", out}, 2, {"no scene"}, out);
  expect_failure({"render", kTeapots, "--out", dir / "o.bmp"}, 2, {"o.bmp"}, dir / "o.bmp");
}

}  // namespace

// The GL path from the dof command: dof gl-info, the one-line error when GL is too old, and
// dof apply / dof render with --path gl against --path cpu.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli_test_helpers.h"
#include "gl_test_context.h"

namespace {

using clitest::run_dof;

// dof gl-info decides for the command-line tests: without a GL context here they skip
// (except in CI, as the other GL tests).
#define REQUIRE_DOF_GL()                                                         \
  do {                                                                           \
    const clitest::RunResult info = run_dof({"gl-info"});                        \
    if (info.status != 0) {                                                      \
      if (::gltest::in_ci()) FAIL() << "dof gl-info failed in CI: " << info.err; \
      GTEST_SKIP() << "no GL context: " << info.err;                             \
    }                                                                            \
  } while (0)

TEST(GlCli, GlInfoNamesTheRenderer) {
  REQUIRE_DOF_GL();
  const clitest::RunResult r = run_dof({"gl-info"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("GL_RENDERER "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("GL_VERSION  4."), std::string::npos) << r.out;
}

// Too old a GL (Mesa told to offer 3.3) is one line on stderr and status 1.
TEST(GlCli, TooOldAGlIsOneClearLine) {
  REQUIRE_DOF_GL();
  ::setenv("MESA_GL_VERSION_OVERRIDE", "3.3", 1);
  const clitest::RunResult r = run_dof({"gl-info"});
  ::unsetenv("MESA_GL_VERSION_OVERRIDE");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("dof gl-info: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("GL 4.5 core"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3.3"), std::string::npos) << r.err;
}

TEST(GlCli, ApplyOnGlMatchesTheCpuPath) {
  REQUIRE_DOF_GL();
  clitest::TempDir dir;
  const int w = 48, h = 32;
  std::vector<float> px;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool near = x < w / 3;
      px.insert(px.end(), {(x % 5) * 0.2f, (y % 3) * 0.3f, near ? 4.0f : 0.5f,
                           near ? 1.0f : 2.0f + 0.2f * y});
    }
  clitest::write_exr(dir / "in.exr", w, h, {"R", "G", "B", "Z"}, px);
  const std::vector<std::string> common = {
      "--color", dir / "in.exr", "--depth", dir / "in.exr", "--focus", "1", "--f-number", "1.4"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {"apply"};
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const clitest::RunResult gl = run_dof(with({"--out", dir / "gl.exr", "--path", "gl"}));
  ASSERT_EQ(gl.status, 0) << gl.err;
  EXPECT_NE(gl.out.find("GL path: "), std::string::npos) << gl.out;
  const clitest::RunResult cpu = run_dof(with({"--out", dir / "cpu.exr"}));
  ASSERT_EQ(cpu.status, 0) << cpu.err;
  const clitest::Image a = clitest::read_image(dir / "gl.exr"),
                       b = clitest::read_image(dir / "cpu.exr");
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  float worst = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    worst = std::max(worst, std::abs(a.pixels[i] - b.pixels[i]));
  EXPECT_LE(worst, 1e-4f);
  // And a usage error for an unknown path, before any work.
  EXPECT_EQ(run_dof(with({"--out", dir / "x.exr", "--path", "vulkan"})).status, 2);
}

TEST(GlCli, RenderOnGlWritesTheFrame) {
  REQUIRE_DOF_GL();
  clitest::TempDir dir;
  const clitest::RunResult r =
      run_dof({"render", std::string(BOKEH_SCENE_DIR) + "/teapots.glb", "--out", dir / "t.exr",
               "--width", "160", "--height", "90", "--path", "gl", "--shading", "depth"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("G-buffer"), std::string::npos) << r.out;
  const clitest::Image img = clitest::read_image(dir / "t.exr");
  ASSERT_EQ(img.width, 160);
  // Depth shading: 1 / (1 + depth) in (0, 1) on the teapots, and channel Z in metres.
  const int z =
      static_cast<int>(std::find(img.names.begin(), img.names.end(), "Z") - img.names.begin());
  ASSERT_LT(z, img.channels);
  const float d = img.at(80, 60, z);
  EXPECT_TRUE(std::isfinite(d) && d > 0.5f && d < 50.0f) << d;
  EXPECT_NEAR(img.at(80, 60, 0), 1.0f / (1.0f + d), 1e-4f);
}

}  // namespace

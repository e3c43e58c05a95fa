// Smoke test of the windowed sample: dofgame under xvfb-run (Mesa llvmpipe) plays a short
// script, aims, saves a screenshot of the window and quits. The screenshot must show the
// scene: not blank, not the window's clear colour.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

bool have_xvfb_run() {
  return std::system("command -v xvfb-run >/dev/null 2>&1") == 0;
}

TEST(GameWindow, ScriptedRunSavesAScreenshotOfTheScene) {
  if (!have_xvfb_run()) GTEST_SKIP() << "xvfb-run is not installed (scripts/deps.sh)";
  const auto dir = std::filesystem::temp_directory_path() / "bokeh_test_game_window";
  std::filesystem::remove_all(dir);
  const std::string shot = (dir / "shot.png").string();
  // Under ASan, dofgame runs with every check but LeakSanitizer's: the GL driver leaks two
  // small blocks (112 bytes) from a library it has unloaded by exit, so no suppression can
  // name it. The rest of this suite keeps leak checking.
  const std::string env = GAME_SANITIZED ? "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 " : "";
  const std::string cmd = env + "xvfb-run -a -s '-screen 0 1024x768x24' '" + DOFGAME_EXE +
                          "' --scene atrium --width 640 --height 360 --script '" +
                          BOKEH_GAME_ASSETS + "/smoke.txt' --screenshot '" + shot + "' > '" +
                          (dir / "log.txt").string() + "' 2>&1";
  std::filesystem::create_directories(dir);
  const int rc = std::system(cmd.c_str());
  ASSERT_EQ(rc, 0) << "dofgame under xvfb-run failed; see " << (dir / "log.txt");

  auto in = OIIO::ImageInput::open(shot);
  ASSERT_TRUE(in) << "no screenshot at " << shot;
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, 640);
  EXPECT_EQ(spec.height, 360);
  std::vector<unsigned char> px(static_cast<std::size_t>(spec.width) * spec.height * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  in->close();

  // The window's clear colour is (0.25, 0, 0.25): 8-bit (64, 0, 64). The scene covers the
  // whole window, so almost no pixel may be that, and the image must vary (not one colour).
  std::size_t clear = 0;
  double sum = 0, sum2 = 0;
  const std::size_t n = px.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    const int r = px[3 * i], g = px[3 * i + 1], b = px[3 * i + 2];
    if (std::abs(r - 64) <= 2 && g <= 2 && std::abs(b - 64) <= 2) ++clear;
    const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    sum += y;
    sum2 += y * y;
  }
  const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  EXPECT_LT(static_cast<double>(clear) / n, 0.01) << "screenshot is mostly the clear colour";
  EXPECT_GT(mean, 20.0) << "screenshot is (nearly) black";
  EXPECT_GT(sd, 10.0) << "screenshot is one flat colour";
  std::filesystem::remove_all(dir);
}

// The columns of dofgame's timing.csv, by name, one vector per column.
std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> columns;
  if (!std::getline(in, line)) return columns;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(row, cell, ','); ++i)
      columns[names[i]].push_back(std::stod(cell));
  }
  return columns;
}

int run_headless(const std::string& path, const std::filesystem::path& out) {
  const std::string env = GAME_SANITIZED ? "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 " : "";
  const std::string cmd = env + "'" + DOFGAME_EXE + "' --headless --path " + path +
                          " --scene atrium --width 192 --height 108 --frame-every 0 --script '" +
                          BOKEH_GAME_ASSETS + "/ads_atrium.txt' --out '" + out.string() + "' > '" +
                          out.string() + ".log' 2>&1";
  return std::system(cmd.c_str());
}

// The GL path (GL renderer, GL depth of field, read back) on headless EGL: the scripted aim
// reads the same depths under the crosshair as the CPU path, so the focus follows the script
// the same way.
TEST(GamePaths, GlPathFocusFollowsTheScriptLikeTheCpuPath) {
  if (!DOFGAME_HAS_GL) GTEST_SKIP() << "built without the GL path";
  const auto dir = std::filesystem::temp_directory_path() / "bokeh_test_game_paths";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_EQ(run_headless("cpu", dir / "cpu"), 0);
  if (run_headless("gl", dir / "gl") != 0) {
    std::ifstream log(dir / "gl.log");
    std::stringstream text;
    text << log.rdbuf();
    if (text.str().find("no GL 4.5 context") != std::string::npos)
      GTEST_SKIP() << "no GL 4.5 here: " << text.str();
    FAIL() << "dofgame --path gl failed: " << text.str();
  }
  auto cpu = read_csv(dir / "cpu" / "timing.csv");
  auto gl = read_csv(dir / "gl" / "timing.csv");
  ASSERT_EQ(cpu["frame"].size(), 80u);
  ASSERT_EQ(gl["frame"].size(), 80u);
  for (std::size_t i = 0; i < 80; ++i) {
    const double c = cpu["crosshair_m"][i], g = gl["crosshair_m"][i];
    EXPECT_NEAR(g, c, 0.02 * c) << "frame " << i;
    EXPECT_NEAR(gl["focus_m"][i], cpu["focus_m"][i], 0.02 * cpu["focus_m"][i]) << "frame " << i;
  }
  // And what the script asks for: 3.5 m on the wall while aimed, the sky far.
  EXPECT_NEAR(gl["focus_m"][28], 3.5, 0.05);  // t = 1.45 s
  EXPECT_GT(gl["focus_m"][73], 100.0);        // t = 3.7 s
  std::filesystem::remove_all(dir);
}

}  // namespace

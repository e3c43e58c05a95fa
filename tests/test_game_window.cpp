// Smoke test of the windowed sample: dofgame under xvfb-run (Mesa llvmpipe) plays a short
// script, aims, saves a screenshot of the window and quits. The screenshot must show the
// scene: not blank, not the window's clear colour.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

  // Right way up: the strip right of the panel, row by row, follows the same script's
  // headless frames (a frame near the screenshot's time), not those frames turned over. The
  // window's rows run bottom-up, the frame's top-down; a blit that missed the turn shows
  // the scene upside down (correlation about -0.1 against 0.98).
  const auto strip_profile = [](const std::vector<unsigned char>& rgb, int w, int h) {
    std::vector<double> rows(static_cast<std::size_t>(h), 0.0);
    const int x0 = w * 9 / 10;
    for (int y = 0; y < h; ++y) {
      for (int x = x0; x < w; ++x) {
        const unsigned char* p = &rgb[3 * (static_cast<std::size_t>(y) * w + x)];
        rows[static_cast<std::size_t>(y)] += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
      }
      rows[static_cast<std::size_t>(y)] /= w - x0;
    }
    return rows;
  };
  const auto correlation = [](const std::vector<double>& a, const std::vector<double>& b) {
    double ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ma += a[i] / a.size();
      mb += b[i] / b.size();
    }
    double ab = 0, aa = 0, bb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ab += (a[i] - ma) * (b[i] - mb);
      aa += (a[i] - ma) * (a[i] - ma);
      bb += (b[i] - mb) * (b[i] - mb);
    }
    return ab / std::sqrt(aa * bb + 1e-30);
  };
  const auto headless = dir / "headless";
  const std::string headless_cmd = env + "'" + DOFGAME_EXE +
                                   "' --headless --scene atrium --width 640 --height 360 "
                                   "--script '" +
                                   BOKEH_GAME_ASSETS + "/smoke.txt' --out '" + headless.string() +
                                   "' > '" + (dir / "headless_log.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(headless_cmd.c_str()), 0) << "see " << (dir / "headless_log.txt");
  const std::vector<double> shot_rows = strip_profile(px, spec.width, spec.height);
  double best = -2, best_flipped = -2;
  for (int f = 20; f <= 36; ++f) {  // the script's 1.0 s screenshot, at 30 frames a second
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", f);
    auto frame_in = OIIO::ImageInput::open((headless / name).string());
    if (!frame_in) continue;
    std::vector<unsigned char> frame(px.size());
    const bool read = frame_in->spec().width == spec.width &&
                      frame_in->spec().height == spec.height &&
                      frame_in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, frame.data());
    frame_in->close();
    if (!read) continue;
    std::vector<double> rows = strip_profile(frame, spec.width, spec.height);
    best = std::max(best, correlation(shot_rows, rows));
    std::reverse(rows.begin(), rows.end());
    best_flipped = std::max(best_flipped, correlation(shot_rows, rows));
  }
  EXPECT_GT(best, 0.6) << "the window shows no headless frame of the same script";
  EXPECT_GT(best, best_flipped + 0.3) << "the window's picture is upside down";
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

// The iron sights on the GL path: drawn into the GL renderer's colour and depth before its
// depth of field, as the CPU path draws them into its frame. Aimed at the atrium's west wall
// 3.5 m away, the sights (0.3 and 0.6 m) are far before the focus: if the GL depth lacked
// them they would be sharp there (at the wall's depth), if the colour lacked them, absent.
// Both paths' final frames must show them alike: dark inside the rear sight, its outer edge
// spread alike.
TEST(GamePaths, GlPathBlursTheIronSightsLikeTheCpuPath) {
  if (!DOFGAME_HAS_GL) GTEST_SKIP() << "built without the GL path";
  const auto dir = std::filesystem::temp_directory_path() / "bokeh_test_game_sights";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream script(dir / "aim.txt");
    script << "fps 10\nduration 0.6\nat 0 pose -12 1.7 0.6 yaw -90 pitch 0\n"
              "at 0.05 pose -12 1.7 0.6 yaw -90 pitch 0\nat 0 press mouse_right\n";
  }
  auto run = [&](const std::string& path) {
    const std::string env = GAME_SANITIZED ? "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 " : "";
    const std::string out = (dir / path).string();
    const std::string cmd = env + "'" + DOFGAME_EXE + "' --headless --path " + path +
                            " --scene atrium --width 640 --height 360 --format exr --script '" +
                            (dir / "aim.txt").string() + "' --out '" + out + "' > '" + out +
                            ".log' 2>&1";
    return std::system(cmd.c_str());
  };
  ASSERT_EQ(run("cpu"), 0);
  if (run("gl") != 0) {
    std::ifstream log(dir / "gl.log");
    std::stringstream text;
    text << log.rdbuf();
    if (text.str().find("no GL 4.5 context") != std::string::npos)
      GTEST_SKIP() << "no GL 4.5 here: " << text.str();
    FAIL() << "dofgame --path gl failed: " << text.str();
  }
  auto green = [&](const std::string& path) {  // the last frame's green channel
    auto in = OIIO::ImageInput::open((dir / path / "frame_00005.exr").string());
    EXPECT_TRUE(in) << path;
    std::vector<float> g;
    if (!in) return g;
    g.resize(640 * 360);
    EXPECT_TRUE(in->read_image(0, 0, 1, 2, OIIO::TypeDesc::FLOAT, g.data()));
    return g;
  };
  const std::vector<float> cpu = green("cpu"), gl = green("gl");
  ASSERT_EQ(cpu.size(), 640u * 360u);
  ASSERT_EQ(gl.size(), 640u * 360u);
  auto at = [](const std::vector<float>& g, int x, int y) {
    return g[static_cast<std::size_t>(y) * 640 + x];
  };
  // A row through the rear sight (720-line pixels halved: it spans x = 270..314, top at 188).
  const int row = 180 + 30;
  const float wall = at(cpu, 200, row);  // left of the sight, beyond its blur
  ASSERT_GT(wall, 0.0f);
  for (const auto* g : {&cpu, &gl}) {
    EXPECT_LT(at(*g, 292, row), 0.25f * wall);      // the rear sight's middle: dark metal
    EXPECT_GT(at(*g, 292, row - 40), 0.5f * wall);  // above the sights: the wall
  }
  // The outer edge's blur: the same profile on both paths, within 10 % of the wall's level.
  for (int x = 240; x < 300; ++x)
    EXPECT_NEAR(at(gl, x, row), at(cpu, x, row), 0.1f * wall) << "x " << x;
  // Blurred, not sharp: a few pixels outside the sight, its blur already darkens the wall.
  EXPECT_LT(at(gl, 266, row), 0.9f * at(gl, 230, row));
  std::filesystem::remove_all(dir);
}

}  // namespace

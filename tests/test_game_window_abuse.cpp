// The windowed sample under abuse, on a virtual X server (xvfb-run, Mesa llvmpipe): while dofgame
// plays a script, this test, as another X client, storms the window with resizes (down to
// 1x1), takes its focus away and gives it back, and unmaps and maps it. dofgame must carry on
// to the script's end and exit 0, and its last screenshot must be the scene at the window's
// last size. (A minimised window's 0x0 framebuffer and the pointer after a focus change are
// tested without a window in test_game_abuse.cpp: Xvfb has no window manager to minimise.)
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

// Last: Xlib's macros (None, Bool, Status) would break the headers above.
#include <X11/Xlib.h>
#include <X11/Xutil.h>

namespace {

namespace fs = std::filesystem;

Window find_window(Display* dpy, Window w, const char* name) {
  char* title = nullptr;
  if (XFetchName(dpy, w, &title) && title) {
    const bool match = std::strcmp(title, name) == 0;
    XFree(title);
    if (match) return w;
  }
  Window root, parent, *children = nullptr;
  unsigned n = 0;
  Window found = 0;
  if (XQueryTree(dpy, w, &root, &parent, &children, &n)) {
    for (unsigned i = 0; i < n && !found; ++i) found = find_window(dpy, children[i], name);
    if (children) XFree(children);
  }
  return found;
}

void pause_ms(int ms) {
  std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

TEST(GameWindowAbuse, ResizeStormFocusChangesAndUnmapping) {
  // The X server is xvfb-run's (tests/CMakeLists.txt runs this test under it), found through
  // DISPLAY and XAUTHORITY as dofgame finds it. An Xvfb of its own, on the first free display
  // (-displayfd, so :0), took no client in CI: most likely another server's abstract socket
  // of that name, outside the test's /tmp, answered and refused us.
  const char* display_env = std::getenv("DISPLAY");
  if (!display_env || !*display_env)
    GTEST_SKIP() << "no DISPLAY: run this test under xvfb-run (ctest does)";
  const std::string display = display_env;
  Display* dpy = XOpenDisplay(display.c_str());
  ASSERT_TRUE(dpy) << "the X server at " << display << " took no client";
  const fs::path dir = fs::temp_directory_path() / "bokeh_test_game_window_abuse";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    // Long enough in real time for the abuse below, with a walk, an aim and a screenshot at
    // the end.
    std::ofstream script(dir / "abuse.txt");
    script << "duration 9\nat 0.0 pose -12 1.7 0.6 look 15.5 2.5 0\nat 0.5 press w\n"
              "at 1.0 press mouse_right\nat 3 release mouse_right\nat 8.5 screenshot\n";
  }
  const fs::path shot = dir / "shot.png", log = dir / "log.txt";
  const pid_t game = ::fork();
  if (game == 0) {
    // As in test_game_window.cpp: under ASan the GL driver's leaks are not ours.
    if (GAME_SANITIZED) ::setenv("ASAN_OPTIONS", "detect_leaks=0:abort_on_error=1", 1);
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(out, 2);
    ::execl(DOFGAME_EXE, DOFGAME_EXE, "--scene", "atrium", "--width", "320", "--height", "180",
            "--script", (dir / "abuse.txt").c_str(), "--screenshot", shot.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  Window win = 0;
  for (int i = 0; i < 600 && !win; ++i) {  // up to a minute: the scene loads first
    win = find_window(dpy, DefaultRootWindow(dpy), "dofgame");
    if (!win) pause_ms(100);
  }
  ASSERT_TRUE(win) << "no dofgame window";
  pause_ms(300);
  std::mt19937 rng(2);
  // A resize storm: 1x1, slivers and odd sizes, some faster than a frame.
  for (int i = 0; i < 60; ++i) {
    unsigned w = 1 + rng() % 400, h = 1 + rng() % 300;
    if (i % 10 == 0) w = h = 1;
    if (i % 10 == 5) w = 1;
    XResizeWindow(dpy, win, w, h);
    XSync(dpy, False);
    pause_ms(i % 3 == 0 ? 0 : 15);
  }
  // Focus away (to the root) and back, three times, with the window's pointer grab in force.
  for (int i = 0; i < 3; ++i) {
    XSetInputFocus(dpy, win, RevertToPointerRoot, CurrentTime);
    XSync(dpy, False);
    pause_ms(100);
    XSetInputFocus(dpy, PointerRoot, RevertToPointerRoot, CurrentTime);
    XSync(dpy, False);
    pause_ms(100);
  }
  // Unmapped (what a minimise does to the window here) and mapped again.
  XUnmapWindow(dpy, win);
  XSync(dpy, False);
  pause_ms(300);
  XMapWindow(dpy, win);
  XResizeWindow(dpy, win, 200, 120);
  XSync(dpy, False);
  XCloseDisplay(dpy);

  int status = 0;
  for (int i = 0; i < 1200; ++i) {  // the script's end, at most two minutes
    if (::waitpid(game, &status, WNOHANG) == game) break;
    pause_ms(100);
    if (i == 1199) {
      ::kill(game, SIGKILL);
      ::waitpid(game, &status, 0);
    }
  }
  std::ifstream in_log(log);
  std::stringstream text;
  text << in_log.rdbuf();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "dofgame failed:\n" << text.str();

  auto in = OIIO::ImageInput::open(shot.string());
  ASSERT_TRUE(in) << "no screenshot; log:\n" << text.str();
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, 200);
  EXPECT_EQ(spec.height, 120);
  std::vector<unsigned char> px(static_cast<std::size_t>(spec.width) * spec.height * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  in->close();
  double sum = 0, sum2 = 0;
  const std::size_t n = px.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    const double y = 0.2126 * px[3 * i] + 0.7152 * px[3 * i + 1] + 0.0722 * px[3 * i + 2];
    sum += y;
    sum2 += y * y;
  }
  const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  EXPECT_GT(mean, 20.0) << "screenshot is (nearly) black";
  EXPECT_GT(sd, 10.0) << "screenshot is one flat colour";
  fs::remove_all(dir);
}

}  // namespace

// The dof command under hostile inputs and faults: images whose header claims a huge size,
// non-finite pixels, scenes reaching outside their folder, a full disk, an unwritable folder,
// an output that is an input, a damaged truth cache entry, an interrupted run and two runs
// filling one cache entry at once.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_helpers.h"
#include "gltf_test_util.h"

namespace fs = std::filesystem;
using clitest::run_dof;
using clitest::TempDir;

namespace {

// Pixels and channel names (an EXR's bytes also hold the time it was written).
std::vector<float> pixels(const std::string& path) {
  return clitest::read_image(path).pixels;
}

bool contains(const std::string& text, const std::string& needle) {
  return text.find(needle) != std::string::npos;
}

// Files whose name marks a temporary (".NAME.tmp-PID"): what an interrupted write leaves.
int partial_files(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    n += contains(e.path().filename().string(), ".tmp-") ? 1 : 0;
  return n;
}

void write_rgbz(const std::string& path, int w, int h, float color, float depth) {
  std::vector<float> px;
  for (int i = 0; i < w * h; ++i) px.insert(px.end(), {color, color * 0.5f, 0.25f, depth});
  clitest::write_exr(path, w, h, {"R", "G", "B", "Z"}, px);
}

std::vector<std::string> truth_args(const TempDir& d, const std::string& out) {
  return {"truth",       std::string(BOKEH_SCENE_DIR) + "/teapots.glb",
          "--out",       out,
          "--width",     "24",
          "--height",    "16",
          "--samples",   "16",
          "--threads",   "1",
          "--cache-dir", d / "cache"};
}

// Starts dof without waiting; returns its pid.
pid_t spawn_dof(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {DOF_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> c;
    for (std::string& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(c[0], c.data());
    ::_exit(127);
  }
  return pid;
}

int wait_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TEST(CliFaults, ImageHeaderClaimingAHugeSizeIsRefusedBeforeAllocation) {
  TempDir d;
  // 80 bytes claiming 60000x60000 (14 GB as float RGB): refused from the header.
  gltf_test::WriteFile(d / "huge.png", gltf_test::PngClaiming(60000, 60000));
  write_rgbz(d / "depth.exr", 4, 4, 1.0f, 5.0f);
  const auto r = run_dof(
      {"apply", "--color", d / "huge.png", "--depth", d / "depth.exr", "--out", d / "out.exr"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "60000x60000")) << r.err;
  EXPECT_TRUE(contains(r.err, "over the limit")) << r.err;
  EXPECT_FALSE(fs::exists(d / "out.exr"));
  // The same header as the depth file.
  gltf_test::WriteFile(d / "huge.exr.png", gltf_test::PngClaiming(20000, 1));
  const auto r2 = run_dof(
      {"apply", "--color", d / "depth.exr", "--depth", d / "huge.exr.png", "--out", d / "out.exr"});
  EXPECT_EQ(r2.status, 1) << r2.err;
  EXPECT_TRUE(contains(r2.err, "20000x1")) << r2.err;
}

TEST(CliFaults, NonFiniteFilesAreRefusedUnlessAccepted) {
  TempDir d;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> px;
  for (int i = 0; i < 16 * 8; ++i) {
    const float c = i == 40 ? nan : i == 41 ? inf : i == 42 ? 3.0e38f : 0.5f;
    px.insert(px.end(), {c, 0.5f, 0.5f, i == 70 ? nan : i == 71 ? -2.0f : 4.0f});
  }
  clitest::write_exr(d / "bad.exr", 16, 8, {"R", "G", "B", "Z"}, px);
  const std::vector<std::string> args = {"apply",       "--color", d / "bad.exr", "--depth",
                                         d / "bad.exr", "--out",   d / "out.exr"};
  const auto refused = run_dof(args);
  EXPECT_EQ(refused.status, 1);
  EXPECT_TRUE(contains(refused.err, "non-finite")) << refused.err;
  std::vector<std::string> accept = args;
  accept.push_back("--accept-non-finite");
  const auto r = run_dof(accept);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "2 non-finite colour values and 2 NaN or negative depths")) << r.err;
  const clitest::Image out = clitest::read_image(d / "out.exr");
  int non_finite = 0;
  for (float v : out.pixels) non_finite += std::isfinite(v) ? 0 : 1;
  EXPECT_EQ(non_finite, 0);
}

TEST(CliFaults, FullDiskUnwritableFolderAndOutputThatIsAnInput) {
  TempDir d;
  write_rgbz(d / "in.exr", 8, 8, 1.0f, 5.0f);
  const std::string before = clitest::read_text(d / "in.exr");
  const auto apply_to = [&](const std::string& out) {
    return run_dof({"apply", "--color", d / "in.exr", "--depth", d / "in.exr", "--out", out});
  };
  // A full disk: every write fails with ENOSPC, which buffered writes would lose at close.
  fs::create_symlink("/dev/full", d / "full.exr");
  fs::create_symlink("/dev/full", d / "full.png");
  for (const char* name : {"full.exr", "full.png"}) {
    const auto r = apply_to(d / name);
    EXPECT_EQ(r.status, 1) << name;
    EXPECT_TRUE(contains(r.err, "No space left on device")) << r.err;
  }
  // A folder nothing can be created in, even by root.
  const auto proc = apply_to("/proc/bokeh_test_out.exr");
  EXPECT_EQ(proc.status, 1);
  EXPECT_TRUE(contains(proc.err, "/proc")) << proc.err;
  EXPECT_FALSE(fs::exists("/proc/bokeh_test_out.exr"));
  // A read-only folder (permissions do not stop root, so only checked for other users).
  fs::create_directory(d / "ro");
  fs::permissions(d / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  if (::geteuid() != 0) {
    const auto ro = apply_to(d / "ro/out.exr");
    EXPECT_EQ(ro.status, 1);
    EXPECT_TRUE(contains(ro.err, "not writable")) << ro.err;
  }
  fs::permissions(d / "ro", fs::perms::owner_all);
  // The output is the input, by another name.
  fs::create_symlink(d / "in.exr", d / "alias.exr");
  const auto same = apply_to(d / "alias.exr");
  EXPECT_EQ(same.status, 2);
  EXPECT_TRUE(contains(same.err, "refusing to overwrite an input")) << same.err;
  EXPECT_EQ(clitest::read_text(d / "in.exr"), before);
  EXPECT_EQ(partial_files(d.path()), 0);
}

TEST(CliFaults, SceneUrisOutsideTheFolderNeedTheFlag) {
  TempDir d;
  fs::create_directories(d.path() / "scene");
  gltf_test::GltfBuilder b;
  b.AddTriangleMesh({{0, 0, -2}, {1, 0, -2}, {0, 1, -2}});
  b.AddNode(gltf_test::Json::Object({{"mesh", 0}}));
  b.AddScene({0});
  b.WriteGltf(d.path() / "scene" / "s.gltf");
  fs::rename(d.path() / "scene" / "s.bin", d.path() / "s.bin");
  std::string text = clitest::read_text(d / "scene/s.gltf");
  text.replace(text.find("\"s.bin\""), 7, "\"../s.bin\"");
  clitest::write_text(d / "scene/s.gltf", text);
  const std::vector<std::string> args = {
      "render", d / "scene/s.gltf",  "--out", d / "r.exr",       "--width", "8", "--height",
      "8",      "--camera-position", "0,0,0", "--camera-target", "0,0,-1"};
  const auto refused = run_dof(args);
  EXPECT_EQ(refused.status, 1);
  EXPECT_TRUE(contains(refused.err, "refused URI '../s.bin'")) << refused.err;
  std::vector<std::string> allowed = args;
  allowed.push_back("--allow-outside-paths");
  EXPECT_EQ(run_dof(allowed).status, 0);
}

TEST(CliFaults, DamagedTruthCacheEntryIsRenderedAgain) {
  TempDir d;
  ASSERT_EQ(run_dof(truth_args(d, d / "a.exr")).status, 0);
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(d.path() / "cache")) entries.push_back(e.path());
  ASSERT_EQ(entries.size(), 1u);
  const std::string good = clitest::read_text(entries[0].string());
  // Truncated, then one byte changed deep in the pixels.
  fs::resize_file(entries[0], good.size() / 2);
  auto r = run_dof(truth_args(d, d / "b.exr"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "damaged")) << r.err;
  EXPECT_EQ(pixels(d / "b.exr"), pixels(d / "a.exr"));
  std::string flipped = clitest::read_text(entries[0].string());
  ASSERT_EQ(flipped.size(), good.size());  // rewritten whole (only its time stamp differs)
  flipped[flipped.size() - 20] ^= 0x40;
  clitest::write_text(entries[0].string(), flipped);
  r = run_dof(truth_args(d, d / "c.exr"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "damaged")) << r.err;
  EXPECT_EQ(pixels(d / "c.exr"), pixels(d / "a.exr"));
  // An intact entry is served as it is.
  r = run_dof(truth_args(d, d / "e.exr"));
  EXPECT_FALSE(contains(r.err, "damaged")) << r.err;
}

TEST(CliFaults, InterruptedAndConcurrentTruthRunsLeaveNoPartialFile) {
  TempDir d;
  ASSERT_EQ(run_dof(truth_args(d, d / "reference.exr")).status, 0);
  const std::vector<float> reference = pixels(d / "reference.exr");
  fs::remove_all(d.path() / "cache");
  // Interrupted at several moments: whatever it was doing, no temporary is left and an output
  // that exists is whole.
  for (int signal : {SIGINT, SIGTERM})
    for (int delay_ms : {0, 20, 60, 150}) {
      const pid_t pid = spawn_dof(truth_args(d, d / "x.exr"));
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      ::kill(pid, signal);
      wait_status(pid);
      EXPECT_EQ(partial_files(d.path()), 0) << "signal " << signal << " after " << delay_ms;
      if (fs::exists(d / "x.exr")) {
        EXPECT_EQ(pixels(d / "x.exr"), reference);
      }
      fs::remove(d / "x.exr");
      fs::remove_all(d.path() / "cache");
    }
  // Two runs filling the same cache entry at once: both end with the right image.
  const pid_t a = spawn_dof(truth_args(d, d / "a.exr"));
  const pid_t b = spawn_dof(truth_args(d, d / "b.exr"));
  EXPECT_EQ(wait_status(a), 0);
  EXPECT_EQ(wait_status(b), 0);
  EXPECT_EQ(pixels(d / "a.exr"), reference);
  EXPECT_EQ(pixels(d / "b.exr"), reference);
  EXPECT_EQ(partial_files(d.path()), 0);
  const auto again = run_dof(truth_args(d, d / "c.exr"));
  EXPECT_FALSE(contains(again.err, "damaged")) << again.err;
  EXPECT_EQ(pixels(d / "c.exr"), reference);
}

namespace {

// As spawn_dof, with stderr (warnings) to `log`.
pid_t spawn_dof_logging(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv = {DOF_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> c;
    for (std::string& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    const int err = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(null, 1);
    ::dup2(err, 2);
    ::execv(c[0], c.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace

// Eight runs of one request started 15 ms apart: the first render the truth and store it, each
// through a temporary of its own renamed over the entry; the later ones find the entry and
// read it, some while another run is still replacing it. No reader may see a torn entry (its
// checksum would call it damaged), and every output is the right image.
TEST(CliFaults, RunsFillingAndReadingOneCacheEntryAtOnceNeverSeeATornFile) {
  TempDir d;
  ASSERT_EQ(run_dof(truth_args(d, d / "reference.exr")).status, 0);
  const std::vector<float> reference = pixels(d / "reference.exr");
  fs::remove_all(d.path() / "cache");
  constexpr int kRuns = 8;
  std::vector<pid_t> pids;
  for (int i = 0; i < kRuns; ++i) {
    const std::string n = std::to_string(i);
    pids.push_back(spawn_dof_logging(truth_args(d, d / ("out" + n + ".exr")), d / ("log" + n)));
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
  }
  for (int i = 0; i < kRuns; ++i) {
    const std::string n = std::to_string(i);
    EXPECT_EQ(wait_status(pids[static_cast<std::size_t>(i)]), 0) << "run " << i;
    const std::string log = clitest::read_text(d / ("log" + n));
    EXPECT_FALSE(contains(log, "damaged")) << "run " << i << ": " << log;
    EXPECT_FALSE(contains(log, "not cached")) << "run " << i << ": " << log;
    EXPECT_EQ(pixels(d / ("out" + n + ".exr")), reference) << "run " << i;
  }
  EXPECT_EQ(partial_files(d.path()), 0);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(d.path() / "cache")) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1);
  const auto again = run_dof(truth_args(d, d / "again.exr"));
  EXPECT_FALSE(contains(again.err, "damaged")) << again.err;
  EXPECT_EQ(pixels(d / "again.exr"), reference);
}

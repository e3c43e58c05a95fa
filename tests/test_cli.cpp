// The dof binary end to end: every bad input gives one "dof SUB: error: ..." line, the right
// exit status and no output file; good inputs give outputs of the right size and kind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_helpers.h"

namespace fs = std::filesystem;
using clitest::RunResult;

namespace {

constexpr int kW = 48, kH = 32;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Depth of the standard test frame: sky (+inf) on top, then 1.5 m, 5 m and 20 m columns.
float frame_depth(int x, int y) {
  if (y < 6) return kInf;
  return x < kW / 3 ? 1.5f : x < 2 * kW / 3 ? 5.0f : 20.0f;
}

std::vector<float> frame_color() {
  std::vector<float> px;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const bool light = x == 40 && y == 3;  // a very bright point in the sky
      px.push_back(light ? 50.0f : 2.0f * x / kW);
      px.push_back(light ? 50.0f : static_cast<float>(y) / kH);
      px.push_back(light ? 50.0f : ((x / 4 + y / 4) % 2 ? 0.8f : 0.1f));
    }
  return px;
}

std::vector<float> frame_depth_pixels(int w = kW, int h = kH) {
  std::vector<float> px;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px.push_back(frame_depth(x, y));
  return px;
}

std::size_t count_lines(const std::string& s) {
  return std::count(s.begin(), s.end(), '\n');
}

class CliApply : public ::testing::Test {
 protected:
  void SetUp() override {
    clitest::write_exr(color, kW, kH, {"R", "G", "B"}, frame_color());
    clitest::write_exr(depth, kW, kH, {"Z"}, frame_depth_pixels());
  }

  std::vector<std::string> apply(const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> a{"apply", "--color", color, "--depth", depth, "--out", out};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  // The command fails with `status`, one stderr line starting "dof SUB: error: " that contains
  // every one of `mentions`, and leaves the folder as it was (no output, no temporary file).
  RunResult expect_error(const std::vector<std::string>& args, int status,
                         const std::vector<std::string>& mentions, const std::string& out = "") {
    const std::vector<std::string> before = dir.list();
    RunResult r = clitest::run_dof(args);
    const std::string prefix = "dof " + args.at(0) + ": error: ";
    EXPECT_EQ(r.status, status) << r.err;
    EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    for (const std::string& m : mentions)
      EXPECT_NE(r.err.find(m), std::string::npos) << m << " not in: " << r.err;
    EXPECT_EQ(r.out, "");
    if (!out.empty()) {
      EXPECT_FALSE(fs::exists(out)) << out;
    }
    EXPECT_EQ(dir.list(), before);
    return r;
  }

  clitest::TempDir dir;
  const std::string color = dir / "color.exr", depth = dir / "depth.exr", out = dir / "out.exr";
};

// ---- Bad input ------------------------------------------------------------------------

TEST_F(CliApply, MissingColorFile) {
  const std::string missing = dir / "nothere.exr";
  expect_error({"apply", "--color", missing, "--depth", depth, "--out", out}, 1,
               {"nothere.exr", "does not exist"}, out);
}

TEST_F(CliApply, MissingDepthFile) {
  expect_error({"apply", "--color", color, "--depth", dir / "nodepth.exr", "--out", out}, 1,
               {"nodepth.exr", "does not exist"}, out);
}

TEST_F(CliApply, UnreadableColorFile) {
  const std::string junk = dir / "junk.exr";
  clitest::write_text(junk, "this is not an image\n");
  expect_error({"apply", "--color", junk, "--depth", depth, "--out", out}, 1,
               {"cannot read colour file", "junk.exr"}, out);
}

TEST_F(CliApply, UnreadableDepthFile) {
  const std::string junk = dir / "junk.exr";
  clitest::write_text(junk, "garbage");
  expect_error({"apply", "--color", color, "--depth", junk, "--out", out}, 1,
               {"cannot read depth file", "junk.exr"}, out);
}

TEST_F(CliApply, SizeMismatch) {
  const std::string small = dir / "small_depth.exr";
  clitest::write_exr(small, 40, 30, {"Z"}, frame_depth_pixels(40, 30));
  expect_error({"apply", "--color", color, "--depth", small, "--out", out}, 1,
               {"48x32", "40x30", "same size"}, out);
}

TEST_F(CliApply, NanDepthNamesFirstBadPixel) {
  std::vector<float> d = frame_depth_pixels();
  d[3 * kW + 5] = std::nanf("");
  d[7 * kW + 9] = std::nanf("");
  clitest::write_exr(depth, kW, kH, {"Z"}, d);
  expect_error(apply(out), 1, {"nan", "pixel (5, 3)"}, out);
}

TEST_F(CliApply, NegativeInfinityDepth) {
  std::vector<float> d = frame_depth_pixels();
  d[10 * kW + 11] = -kInf;
  clitest::write_exr(depth, kW, kH, {"Z"}, d);
  expect_error(apply(out), 1, {"-inf", "pixel (11, 10)"}, out);
}

TEST_F(CliApply, NegativeDepth) {
  std::vector<float> d = frame_depth_pixels();
  d[31 * kW + 47] = -0.5f;
  clitest::write_exr(depth, kW, kH, {"Z"}, d);
  expect_error(apply(out), 1, {"-0.5", "pixel (47, 31)"}, out);
}

TEST_F(CliApply, NonFiniteColour) {
  std::vector<float> c = frame_color();
  c[(2 * kW + 1) * 3 + 1] = std::nanf("");
  clitest::write_exr(color, kW, kH, {"R", "G", "B"}, c);
  expect_error(apply(out), 1, {"colour", "pixel (1, 2)"}, out);
}

TEST_F(CliApply, IntegerDepthRefused) {
  const std::string png = dir / "depth.png";
  clitest::write_8bit(png, kW, kH, 1, std::vector<unsigned char>(kW * kH, 128));
  expect_error({"apply", "--color", color, "--depth", png, "--out", out}, 1, {"uint8", "float"},
               out);
}

TEST_F(CliApply, MissingDepthChannel) {
  expect_error({"apply", "--color", color, "--depth", depth + ":depth.Z", "--out", out}, 1,
               {"no channel 'depth.Z'", "Z"}, out);
}

TEST_F(CliApply, FNumberZero) {
  expect_error(apply(out, {"--f-number", "0"}), 2, {"f-number"}, out);
}

TEST_F(CliApply, FNumberNegative) {
  expect_error(apply(out, {"--f-number=-2"}), 2, {"f-number"}, out);
}

TEST_F(CliApply, FocusNotBeyondFocalLength) {
  expect_error(apply(out, {"--focus", "0.04"}), 2, {"focus distance", "focal length"}, out);
  expect_error(apply(out, {"--focus", "0.05"}), 2, {"focus distance"}, out);
}

TEST_F(CliApply, UnknownMethod) {
  expect_error(apply(out, {"--method", "hexagonal"}), 2, {"unknown method 'hexagonal'"}, out);
}

TEST_F(CliApply, UnknownTarget) {
  expect_error(apply(out, {"--target", "neon"}), 2, {"unknown target 'neon'"}, out);
}

TEST_F(CliApply, UnknownFlag) {
  expect_error(apply(out, {"--bogus", "1"}), 2, {"--bogus"}, out);
}

TEST_F(CliApply, StrayArgument) {
  expect_error(apply(out, {"extra"}), 2, {"'extra'"}, out);
}

TEST_F(CliApply, MissingFlagValue) {
  expect_error(apply(out, {"--focus"}), 2, {"--focus", "needs a value"}, out);
  expect_error(apply(out, {"--focus", "--method", "gaussian"}), 2, {"--focus needs a value"}, out);
  expect_error(apply(out, {"--focus="}), 2, {"--focus needs a value"}, out);
}

TEST_F(CliApply, ValueGivenToSwitch) {
  expect_error(apply(out, {"--no-halo-fix=yes"}), 2, {"--no-halo-fix takes no value"}, out);
}

TEST_F(CliApply, NotANumber) {
  expect_error(apply(out, {"--focus", "far"}), 2, {"--focus", "'far'"}, out);
  expect_error(apply(out, {"--method", "circular", "--radius", "2.5"}), 2, {"--radius", "integer"},
               out);
  expect_error(apply(out, {"--method", "gaussian", "--sigma", "nan"}), 2, {"--sigma"}, out);
}

TEST_F(CliApply, MissingRequiredFlags) {
  expect_error({"apply", "--depth", depth, "--out", out}, 2, {"missing --color"}, out);
  expect_error({"apply", "--color", color, "--out", out}, 2, {"missing --depth"}, out);
  expect_error({"apply", "--color", color, "--depth", depth}, 2, {"missing --out"});
}

TEST_F(CliApply, UnknownOutputFormat) {
  const std::string bmp = dir / "out.bmp";
  expect_error(apply(bmp), 2, {"out.bmp", ".exr"}, bmp);
}

TEST_F(CliApply, HalfOnlyForExr) {
  const std::string png = dir / "out.png";
  expect_error(apply(png, {"--half"}), 2, {"--half"}, png);
}

TEST_F(CliApply, ConflictingEncodings) {
  expect_error(apply(out, {"--srgb", "--linear"}), 2, {"--srgb", "--linear"}, out);
}

TEST_F(CliApply, MissingOutputFolder) {
  const std::string nested = dir / "no/such/folder/out.exr";
  expect_error(apply(nested), 1, {"does not exist"}, nested);
}

TEST_F(CliApply, RefusesToOverwriteInput) {
  const std::string before = clitest::read_text(color);
  expect_error(apply(color), 2, {"refusing to overwrite"});
  expect_error(apply(depth), 2, {"refusing to overwrite"});
  EXPECT_EQ(clitest::read_text(color), before);
}

TEST_F(CliApply, FailureLeavesExistingOutputAlone) {
  clitest::write_text(out, "previous result");
  std::vector<float> d = frame_depth_pixels();
  d[0] = -1.0f;
  clitest::write_exr(depth, kW, kH, {"Z"}, d);
  expect_error(apply(out), 1, {"pixel (0, 0)"});
  EXPECT_EQ(clitest::read_text(out), "previous result");
}

struct QualityCase {
  const char* flag;
  const char* value;
  const char* mention;
  const char* method = nullptr;  // --method for a flag of another method than the default
};

void PrintTo(const QualityCase& q, std::ostream* os) {
  *os << q.flag << ' ' << q.value;
}

class CliQuality : public CliApply, public ::testing::WithParamInterface<QualityCase> {};

TEST_P(CliQuality, OutOfRangeIsAUsageError) {
  const QualityCase& q = GetParam();
  std::vector<std::string> extra = {q.flag, q.value};
  if (q.method) extra.insert(extra.begin(), {"--method", q.method});
  expect_error(apply(out, extra), 2, {q.mention}, out);
}

INSTANTIATE_TEST_SUITE_P(
    Ranges, CliQuality,
    ::testing::Values(QualityCase{"--components", "0", "components must be 1..6", "circular"},
                      QualityCase{"--components", "7", "components must be 1..6", "circular"},
                      QualityCase{"--radius", "0", "radius", "circular"},
                      QualityCase{"--radius", "65", "radius", "circular"},
                      QualityCase{"--rings", "1", "rings"}, QualityCase{"--rings", "9", "rings"},
                      QualityCase{"--points", "11", "Poisson points", "poisson"},
                      QualityCase{"--points", "65", "Poisson points", "poisson"},
                      QualityCase{"--taps", "4", "Gaussian taps", "gaussian"},
                      QualityCase{"--taps", "1", "Gaussian taps", "gaussian"},
                      QualityCase{"--taps", "65", "Gaussian taps", "gaussian"},
                      QualityCase{"--sigma", "0.05", "Gaussian sigma", "gaussian"},
                      QualityCase{"--sigma", "5", "Gaussian sigma", "gaussian"},
                      QualityCase{"--max-coc", "-1", "max CoC"},
                      QualityCase{"--max-coc", "300", "max CoC"},
                      QualityCase{"--threads", "-1", "threads"},
                      QualityCase{"--sensor-width", "0", "sensor width"},
                      QualityCase{"--focal-length", "0", "focal length"},
                      QualityCase{"--focal-range", "0", "focal range"}),
    [](const ::testing::TestParamInfo<QualityCase>& info) {
      std::string name = std::string(info.param.flag + 2) + "_" + info.param.value;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

// ---- Good input -----------------------------------------------------------------------

TEST_F(CliApply, EveryMethodWritesExrOfTheRightSize) {
  for (const char* method : {"circular", "gaussian", "poisson"}) {
    SCOPED_TRACE(method);
    const std::string o = dir / (std::string(method) + ".exr");
    const RunResult r = clitest::run_dof(apply(o, {"--method", method}));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const clitest::Image img = clitest::read_image(o);
    EXPECT_EQ(img.width, kW);
    EXPECT_EQ(img.height, kH);
    EXPECT_EQ(img.channels, 3);
    EXPECT_EQ(img.format, "float");
    for (float v : img.pixels) ASSERT_TRUE(std::isfinite(v));
    // Every method has the shared passes; its own (a blur, or one gather) come between.
    for (const char* pass :
         {"coc", "downsample", "composite", "total", " ms", "target ", "thread", method})
      EXPECT_NE(r.out.find(pass), std::string::npos) << pass << " not in: " << r.out;
  }
  // Only the inputs and the three outputs: no temporary file left behind.
  EXPECT_EQ(dir.list(), (std::vector<std::string>{"circular.exr", "color.exr", "depth.exr",
                                                  "gaussian.exr", "poisson.exr"}));
}

TEST_F(CliApply, AnotherMethodsFlagIsAUsageErrorNamingItsMethod) {
  expect_error(apply(out, {"--method", "circular", "--taps", "7"}), 2,
               {"--taps", "gaussian", "circular"}, out);
  expect_error(apply(out, {"--taps", "7"}), 2, {"--taps", "gaussian", "layered"}, out);  // default
  expect_error(apply(out, {"--method", "gaussian", "--radius", "4"}), 2, {"--radius", "circular"},
               out);
  expect_error(apply(out, {"--method", "circular", "--no-halo-fix"}), 2,
               {"--no-halo-fix", "poisson"}, out);
}

TEST_F(CliApply, PresetSetsTheParametersAndFlagsOverrideIt) {
  RunResult r = clitest::run_dof(apply(out, {"--method", "poisson", "--preset", "poisson64"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("poisson (points 64, halo-fix on)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gather"), std::string::npos) << r.out;
  r = clitest::run_dof(apply(
      out, {"--method", "poisson", "--preset", "poisson64", "--points", "12", "--no-halo-fix"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("poisson (points 12, halo-fix off)"), std::string::npos) << r.out;
  // A preset of another method than the chosen one says whose it is.
  fs::remove(out);
  expect_error(apply(out, {"--preset", "gaussian7"}), 2, {"unknown preset 'gaussian7'", "gaussian"},
               out);
  expect_error(apply(out, {"--method", "gaussian", "--preset", "huge"}), 2,
               {"unknown preset 'huge'", "gaussian7"}, out);
}

TEST_F(CliApply, BlursOutOfFocusAndKeepsFocusSharp) {
  // On a 48-pixel-wide frame the default full-frame sensor gives sub-pixel CoCs; a 3 mm sensor
  // at f/1 makes the sky's CoC about 8 px.
  const RunResult r = clitest::run_dof(apply(out, {"--f-number", "1", "--sensor-width", "3"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const clitest::Image in = clitest::read_image(color), img = clitest::read_image(out);
  // The 5 m column (x 16..31) is in focus: unchanged beyond the reach of the 1.5 m column's
  // blur (CoC about 19 px, so 9.3 px past x = 16: the default, layered, spreads it over the
  // sharp pixels behind it, as a lens does). The bright sky point spreads.
  for (int y = 8; y < kH; ++y)
    for (int x = 27; x < 30; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(img.at(x, y, c), in.at(x, y, c)) << x << "," << y;
  EXPECT_NE(img.at(17, 20, 0), in.at(17, 20, 0));  // the near blur's edge over the sharp column
  EXPECT_LT(img.at(40, 3, 0), 50.0f);
  EXPECT_GT(img.at(42, 3, 0), in.at(42, 3, 0) + 0.1f);
}

// The clamp defaults to what the lens needs for the frame's depths: nothing is cut and nothing
// is said; a smaller clamp given by hand says how many pixels it cuts.
TEST_F(CliApply, ClampIsPhysicalByDefaultAndSaysWhenItBites) {
  const std::vector<std::string> lens = {"--f-number", "1", "--sensor-width", "3"};
  RunResult r = clitest::run_dof(apply(out, lens));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("cuts the blur"), std::string::npos) << r.err;
  const std::size_t at = r.out.find("max CoC ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_GE(std::stod(r.out.substr(at + 8)), 7.0) << r.out;  // the sky's ~8 px, not a fixed 32
  std::vector<std::string> clamped = lens;
  clamped.insert(clamped.end(), {"--max-coc", "2"});
  r = clitest::run_dof(apply(out, clamped));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("cuts the blur of"), std::string::npos) << r.err;
}

TEST_F(CliApply, AllInFocusIsTheIdentity) {
  clitest::write_exr(depth, kW, kH, {"Z"}, std::vector<float>(kW * kH, 5.0f));
  const RunResult r = clitest::run_dof(apply(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const clitest::Image in = clitest::read_image(color), img = clitest::read_image(out);
  EXPECT_EQ(img.pixels, in.pixels);
}

TEST_F(CliApply, EqualsFormAndScalarTarget) {
  const RunResult r = clitest::run_dof(apply(
      out, {"--method=gaussian", "--taps=7", "--focus=4.5", "--target=scalar", "--threads=1"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("gaussian (taps 7, sigma 0.5)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("blur"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("target scalar, 1 thread"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out));
}

// The aperture's shape: layered draws it and prints it; a method that draws round discs only
// refuses it, naming the one that can; a blade count out of range is a usage error.
TEST_F(CliApply, ApertureShapeForTheMethodsThatDrawIt) {
  // A wide blur (f/1 on a 1 mm sensor), so the discs are far wider than the slight blur's.
  const std::vector<std::string> wide = {"--method", "layered",        "--f-number",
                                         "1",        "--sensor-width", "1"};
  std::vector<std::string> shaped = wide;
  shaped.insert(shaped.end(), {"--aperture-blades", "6", "--aperture-rotation", "15"});
  RunResult r = clitest::run_dof(apply(out, shaped));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("aperture 6 blades at 15 deg"), std::string::npos) << r.out;
  const clitest::Image hexagon = clitest::read_image(out);
  r = clitest::run_dof(apply(out, wide));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(clitest::read_image(out).pixels, hexagon.pixels);  // the shape reached the blur
  fs::remove(out);
  r = clitest::run_dof(apply(out, {"--method", "circular", "--aperture-blades", "6"}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("circular draws round discs only"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("layered"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = clitest::run_dof(apply(out, {"--aperture-blades", "2"}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--aperture-blades"), std::string::npos) << r.err;
  r = clitest::run_dof(apply(out, {"--aperture-ratio", "0.5"}));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--aperture-ratio"), std::string::npos) << r.err;
}

TEST_F(CliApply, HalfExr) {
  const RunResult r = clitest::run_dof(apply(out, {"--half"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(clitest::read_image(out).format, "half");
}

TEST_F(CliApply, PngOutputIsTonemapped8Bit) {
  const std::string png = dir / "out.png";
  const RunResult r = clitest::run_dof(apply(png, {"--exposure", "-1"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const clitest::Image img = clitest::read_image(png);
  EXPECT_EQ(img.width, kW);
  EXPECT_EQ(img.height, kH);
  EXPECT_EQ(img.channels, 3);
  EXPECT_EQ(img.format, "uint8");
  for (float v : img.pixels) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
  }
}

TEST_F(CliApply, SrgbPngRoundTripsWhenInFocus) {
  const std::string in_png = dir / "in.png", out_png = dir / "out.png";
  std::vector<unsigned char> px;
  for (int i = 0; i < kW * kH * 3; ++i) px.push_back(static_cast<unsigned char>((i * 7) % 256));
  clitest::write_8bit(in_png, kW, kH, 3, px);
  clitest::write_exr(depth, kW, kH, {"Z"}, std::vector<float>(kW * kH, 5.0f));
  const RunResult r =
      clitest::run_dof({"apply", "--color", in_png, "--depth", depth, "--out", out_png});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("decoded from sRGB"), std::string::npos) << r.out;
  EXPECT_EQ(clitest::read_image(out_png).pixels, clitest::read_image(in_png).pixels);
}

TEST_F(CliApply, DepthFromTheColourFile) {
  // One EXR holding R, G, B and Z: the default picks Z, and so does an explicit :Z.
  std::vector<float> rgbz;
  const std::vector<float> c = frame_color(), d = frame_depth_pixels();
  for (int i = 0; i < kW * kH; ++i)
    rgbz.insert(rgbz.end(), {c[3 * i], c[3 * i + 1], c[3 * i + 2], d[i]});
  const std::string frame = dir / "frame.exr";
  clitest::write_exr(frame, kW, kH, {"R", "G", "B", "Z"}, rgbz);
  for (const std::string& dep : {frame, frame + ":Z"}) {
    const std::string o = dir / "o.exr";
    const RunResult r = clitest::run_dof({"apply", "--color", frame, "--depth", dep, "--out", o});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("depth channel Z"), std::string::npos) << r.out;
    EXPECT_EQ(clitest::read_image(o).width, kW);
    fs::remove(o);
  }
}

TEST_F(CliApply, NamedDepthChannelWithDot) {
  const std::string d2 = dir / "layers.exr";
  std::vector<float> two;
  for (float v : frame_depth_pixels()) two.insert(two.end(), {-1.0f, v});
  clitest::write_exr(d2, kW, kH, {"A", "depth.Z"}, two);
  const RunResult r =
      clitest::run_dof({"apply", "--color", color, "--depth", d2 + ":depth.Z", "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("depth channel depth.Z"), std::string::npos) << r.out;
}

TEST_F(CliApply, GreyColourBecomesRgb) {
  const std::string grey = dir / "grey.exr";
  std::vector<float> g;
  for (int i = 0; i < kW * kH; ++i) g.push_back(static_cast<float>(i % 17) / 8.0f);
  clitest::write_exr(grey, kW, kH, {"Y"}, g);
  const RunResult r = clitest::run_dof({"apply", "--color", grey, "--depth", depth, "--out", out});
  ASSERT_EQ(r.status, 0) << r.err;
  const clitest::Image img = clitest::read_image(out);
  ASSERT_EQ(img.channels, 3);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      ASSERT_EQ(img.at(x, y, 0), img.at(x, y, 1));
      ASSERT_EQ(img.at(x, y, 0), img.at(x, y, 2));
    }
}

TEST_F(CliApply, FocalRangeModel) {
  const RunResult r = clitest::run_dof(apply(out, {"--focal-range", "3", "--focus", "5"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("focal range 3 m"), std::string::npos) << r.out;
}

TEST(CliHelp, ApplyHelpListsEveryFlagWithDefaults) {
  const RunResult r = clitest::run_dof({"apply", "--help"});
  ASSERT_EQ(r.status, 0);
  for (const char* flag : {"--color FILE",      "--depth FILE[:CHANNEL]",
                           "--out FILE",        "--focal-length MM",
                           "--f-number N",      "--focus M",
                           "--sensor-width MM", "--focal-range M",
                           "--method NAME",     "--components N",
                           "--radius N",        "--points N",
                           "--taps N",          "--sigma X",
                           "--preset NAME",     "--no-halo-fix",
                           "--max-coc PX",      "--threads N",
                           "--target NAME",     "--srgb",
                           "--linear",          "--half",
                           "--exposure EV"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  for (const char* text :
       {"[default: 50]", "[default: 2]", "[default: 5]", "[default: 36]", "[default: layered]",
        "[default: 8]", "[default: auto]", "[default: 13]", "[default: 0.5]", "[default: best]",
        "poisson", "gaussian", "hwy-scalar", "avx512", "sRGB"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
}

TEST(CliHelp, ListsSubcommands) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--help"}, {"help"}}) {
    const RunResult r = clitest::run_dof(args);
    EXPECT_EQ(r.status, 0);
    for (const char* sub : {"apply", "kernel", "example", "convert"})
      EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
  }
  const RunResult sub = clitest::run_dof({"help", "kernel"});
  EXPECT_EQ(sub.status, 0);
  EXPECT_NE(sub.out.find("--components N"), std::string::npos);
  const RunResult anyway = clitest::run_dof({"apply", "--bogus", "--help"});
  EXPECT_EQ(anyway.status, 0);
  EXPECT_NE(anyway.out.find("usage: dof apply"), std::string::npos);
}

TEST(CliHelp, UnknownSubcommandAndNoArguments) {
  RunResult r = clitest::run_dof({"blur"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "dof: error: unknown subcommand 'blur' (see dof --help)\n");
  r = clitest::run_dof({});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("usage: dof"), std::string::npos);
}

// ---- kernel -------------------------------------------------------------------------

// Splits the CSV into sections: name -> rows (header first), each row split at commas.
std::vector<std::pair<std::string, std::vector<std::vector<std::string>>>> parse_sections(
    const std::string& csv) {
  std::vector<std::pair<std::string, std::vector<std::vector<std::string>>>> sections;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("# section: ", 0) == 0) {
      sections.push_back({line.substr(11), {}});
      continue;
    }
    if (sections.empty()) throw std::runtime_error("row before any section: " + line);
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    sections.back().second.push_back(cells);
  }
  return sections;
}

TEST(CliKernel, TwoComponentsRadiusEight) {
  const RunResult r = clitest::run_dof({"kernel", "--components", "2", "--radius", "8"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto sections = parse_sections(r.out);
  ASSERT_EQ(sections.size(), 3u);
  EXPECT_EQ(sections[0].first, "taps");
  EXPECT_EQ(sections[1].first, "components");
  EXPECT_EQ(sections[2].first, "summary");
  const auto& taps = sections[0].second;
  ASSERT_EQ(taps.size(), 1u + 2 * 17);
  EXPECT_EQ(taps[0],
            (std::vector<std::string>{"component", "tap", "x", "re", "im", "y_re", "y_im"}));
  for (std::size_t i = 1; i < taps.size(); ++i) ASSERT_EQ(taps[i].size(), 7u);
  const auto& comps = sections[1].second;
  ASSERT_EQ(comps.size(), 3u);
  EXPECT_EQ(comps[0], (std::vector<std::string>{"component", "a", "b", "A", "B"}));
  double sum = std::nan(""), ripple = std::nan("");
  for (const auto& row : sections[2].second) {
    ASSERT_EQ(row.size(), 2u);
    if (row[0] == "sum_2d") sum = std::stod(row[1]);
    if (row[0] == "ripple") ripple = std::stod(row[1]);
  }
  EXPECT_NEAR(sum, 1.0, 1e-4);
  EXPECT_NEAR(ripple, 0.052, 0.005);  // the data file's published 5.2 %
}

TEST(CliKernel, BadInput) {
  struct Case {
    std::vector<std::string> args;
    const char* mention;
  };
  for (const Case& c : {Case{{"kernel", "--components", "7"}, "components"},
                        Case{{"kernel", "--radius", "0"}, "radius"},
                        Case{{"kernel", "--radius", "eight"}, "--radius"},
                        Case{{"kernel", "--radius"}, "needs a value"},
                        Case{{"kernel", "--taps", "3"}, "unknown flag --taps"}}) {
    const RunResult r = clitest::run_dof(c.args);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err.rfind("dof kernel: error: ", 0), 0u) << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(c.mention), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

// ---- example and convert --------------------------------------------------------------

TEST(CliExample, SmallFrame) {
  clitest::TempDir dir;
  const std::string c = dir / "c.exr", d = dir / "d.exr", png = dir / "c.png";
  RunResult r = clitest::run_dof({"example", "--out-color", c, "--out-depth", d, "--width", "96",
                                  "--height", "54", "--samples", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  const clitest::Image color = clitest::read_image(c), depth = clitest::read_image(d);
  EXPECT_EQ(color.width, 96);
  EXPECT_EQ(color.height, 54);
  EXPECT_EQ(color.channels, 3);
  ASSERT_EQ(depth.channels, 1);
  EXPECT_EQ(depth.names[0], "Z");
  int sky = 0, near = 0, focus = 0, far = 0;
  for (float z : depth.pixels) {
    ASSERT_FALSE(std::isnan(z));
    ASSERT_GT(z, 0.0f);
    sky += std::isinf(z);
    near += z < 2.0f;
    focus += z > 4.5f && z < 5.5f;
    far += z > 18.0f && z < 45.0f;
  }
  EXPECT_GT(sky, 0);
  EXPECT_GT(near, 0);
  EXPECT_GT(focus, 0);
  EXPECT_GT(far, 0);
  float brightest = 0;
  for (float v : color.pixels) brightest = std::max(brightest, v);
  EXPECT_GT(brightest, 1.0f);  // HDR lights

  r = clitest::run_dof({"convert", "--in", c, "--out", png});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(clitest::read_image(png).format, "uint8");

  r = clitest::run_dof({"apply", "--color", c, "--depth", d, "--out", dir / "dof.png"});
  ASSERT_EQ(r.status, 0) << r.err;
}

TEST(CliExample, BadInput) {
  clitest::TempDir dir;
  const RunResult r =
      clitest::run_dof({"example", "--out-color", dir / "c.exr", "--out-depth", dir / "d.png"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("dof example: error: ", 0), 0u) << r.err;
  EXPECT_TRUE(dir.list().empty());
}

TEST(CliConvert, RefusesToOverwriteItsInput) {
  clitest::TempDir dir;
  const std::string c = dir / "c.exr";
  clitest::write_exr(c, 4, 4, {"R", "G", "B"}, std::vector<float>(48, 0.5f));
  const RunResult r = clitest::run_dof({"convert", "--in", c, "--out", c});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("refusing to overwrite"), std::string::npos) << r.err;
}

}  // namespace

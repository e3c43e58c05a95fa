// The frame path: the software renderer (or the GL stage), then the depth of field of the
// player's choice, then the tone map to 8-bit for display; and writing frames to files.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <OpenImageIO/imageio.h>

#include "base/timing.h"
#include "game/display_encode.h"
#include "game/game.h"

namespace game {
namespace {

using Clock = std::chrono::steady_clock;
using base::ms_since;

}  // namespace

DofChoice make_choice(std::string_view method, std::string_view quality) {
  if (!postfx::find_method(method))
    throw std::invalid_argument("unknown method '" + std::string(method) + "' (use " +
                                postfx::method_names() + ")");
  DofChoice c;
  c.method = std::string(method);
  set_quality(c, quality);
  return c;
}

void set_quality(DofChoice& c, std::string_view quality) {
  c.quality = std::string(quality);
  const postfx::MethodInfo* m = postfx::find_method(c.method);
  if (const postfx::Preset* p = m ? postfx::find_tier(*m, quality) : nullptr)
    for (const auto& [name, value] : p->values) c.params[name] = value;
}

postfx::DofSettings dof_settings(const DofChoice& c, const postfx::CocSettings& coc) {
  postfx::DofSettings s;
  s.coc = coc;
  s.method = c.method;
  if (const postfx::MethodInfo* m = postfx::find_method(c.method)) {
    for (const auto& [name, value] : c.params)
      if (postfx::find_param(*m, name)) s.params[name] = value;
    if (!m->shapes_aperture) s.coc.lens.aperture = {};
  }
  s.target = c.target;
  s.threads = c.threads;
  return s;
}

void SimdPostFx::configure(const DofChoice& choice_in, const postfx::CocSettings& coc) {
  DofChoice choice = choice_in;
  choice.threads = threads_;
  if (!dof_ || !(choice == choice_)) {
    dof_ = std::make_unique<postfx::DepthOfField>(dof_settings(choice, coc));
    choice_ = choice;
  } else {
    dof_->set_coc(dof_settings(choice, coc).coc);
  }
}

void SimdPostFx::apply(const postfx::ConstRgbView& color, postfx::ConstImageView depth,
                       const postfx::RgbView& out, postfx::PassTimes* times) {
  dof_->apply(color, depth, out, times);
  depth_ = depth;
}

void SimdPostFx::read_coc(const postfx::ImageView& out) {
  const postfx::ConstImageView c = dof_->coc();
  if (c.width != out.width || c.height != out.height) {
    // The chain keeps a full-res CoC only for a method that reads one: the same CoC pass.
    postfx::coc_map(dof_->settings().coc, depth_, out);
    return;
  }
  for (int y = 0; y < out.height; ++y) std::copy_n(c.row(y), out.width, out.row(y));
}

FramePath::FramePath(const engine::Scene& scene, int threads)
    : renderer_(scene, threads), cpu_(threads), threads_(threads) {
  if (renderer_.threads() > 1) helper_ = std::make_unique<HelperThread>();
}

FramePath::~FramePath() = default;

HelperThread::HelperThread() : thread_([this] { loop(); }) {}

HelperThread::~HelperThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void HelperThread::run(std::function<void()> job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = std::move(job);
    busy_ = true;
  }
  wake_.notify_all();
}

void HelperThread::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !busy_; });
}

void HelperThread::loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return quit_ || busy_; });
    if (quit_) return;
    std::function<void()> job = std::move(job_);
    lock.unlock();
    job();
    lock.lock();
    busy_ = false;
    done_.notify_all();
  }
}

std::size_t FramePath::dof_working_bytes() const {
  return last_ == FramePathKind::Gl && gl_ ? gl_->working_bytes() : cpu_.working_bytes();
}

void FramePath::render(const engine::Camera& camera, const GameSettings& s,
                       const postfx::CocSettings& coc, float sights_blend) {
  if (!has(s.path))
    throw std::invalid_argument(std::string("the ") + to_string(s.path) +
                                " frame path is not available here");
  const auto t0 = Clock::now();
  engine::RenderSettings rs;
  rs.width = s.width;
  rs.height = s.height;
  PostFxStage& stage = s.path == FramePathKind::Gl ? *gl_ : static_cast<PostFxStage&>(cpu_);
  if (!stage.render(camera, rs, frame_, times_, s.view == DebugView::Sharp)) {
    renderer_.render(camera, rs, frame_);
    const engine::RenderStats& st = renderer_.stats();
    times_.setup_ms = st.setup_ms;
    times_.raster_ms = st.raster_ms;
    times_.light_ms = st.light_ms;
  }
  keep_probe_depth();
  // The sights go into the frame before the depth of field, which blurs them as it would
  // anything that near: sharp when the focus is near, soft on a far target.
  draw_sights(sights_blend, s.sights, frame_, sights_);
  if (!sights_.empty()) {
    composite_sights(sights_, frame_);
    stage.add_sights(sights_, frame_);
  }
  times_.render_ms = ms_since(t0);

  last_ = s.path;
  stage.configure(s.dof, coc);
  const int w = frame_.width(), h = frame_.height();
  if (out_.width() != w || out_.height() != h) out_ = postfx::RgbImage(w, h);
  const postfx::ConstImageView depth = frame_.depth_view();
  const postfx::ConstRgbView color = frame_.color();
  times_.dof.passes.clear();  // keeps its capacity: no allocation per frame
  const bool need_dof = s.view == DebugView::Final || s.view == DebugView::Coc;
  if (need_dof) stage.apply(color, depth, out_.view(), &times_.dof);
  if (s.view == DebugView::Coc) {
    if (coc_.width() != w || coc_.height() != h) coc_ = postfx::Plane(w, h);
    stage.read_coc(coc_.view());
  }

  const auto t_display = Clock::now();
  rgba_.resize(static_cast<std::size_t>(w) * h * 4);
  const float scale = std::exp2(s.exposure_ev);
  const std::uint32_t* lut = display_lut().data();
  auto display_rows = [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      std::uint8_t* px = rgba_.data() + static_cast<std::size_t>(y) * w * 4;
      switch (s.view) {
        case DebugView::Final:
        case DebugView::Sharp: {
          const bool sharp = s.view == DebugView::Sharp;
          const float* r = sharp ? frame_.red() + y * frame_.stride() : out_.c[0].row(y);
          const float* g = sharp ? frame_.green() + y * frame_.stride() : out_.c[1].row(y);
          const float* b = sharp ? frame_.blue() + y * frame_.stride() : out_.c[2].row(y);
          encode_rgba8_row(r, g, b, w, scale, px);
          break;
        }
        case DebugView::Coc: {  // green in focus, red behind, blue in front (as dof render)
          const float* c = coc_.row(y);
          const float full = coc.max_coc_px;
          for (int x = 0; x < w; ++x, px += 4) {
            const float t = std::min(1.0f, std::abs(c[x]) / full);
            const bool in_focus = std::abs(c[x]) <= 1.0f;
            px[0] = in_focus ? 0 : (c[x] > 0 ? encode_srgb8(lut, t, 1) : 0);
            px[1] = in_focus ? 255 : 0;
            px[2] = in_focus ? 0 : (c[x] < 0 ? encode_srgb8(lut, t, 1) : 0);
            px[3] = 255;
          }
          break;
        }
        case DebugView::Depth: {  // 1 / (1 + depth) as grey: near white, sky black
          const float* d = frame_.depth() + y * frame_.stride();
          for (int x = 0; x < w; ++x, px += 4) {
            const std::uint8_t v = encode_srgb8(lut, 1.0f / (1.0f + d[x]), 1);
            px[0] = px[1] = px[2] = v;
            px[3] = 255;
          }
          break;
        }
      }
    }
  };
  // Half the rows on the helper thread: the tone map is the one pass that would otherwise
  // leave a core idle. Rows are independent, so the result is the same either way.
  if (helper_) {
    helper_->run([&] { display_rows(h / 2, h); });
    display_rows(0, h / 2);
    helper_->wait();
  } else {
    display_rows(0, h);
  }
  times_.display_ms = ms_since(t_display);
  times_.total_ms = ms_since(t0);
}

void FramePath::keep_probe_depth() {
  const int w = frame_.width(), h = frame_.height(), r = kMaxProbeRadiusPx;
  probe_x0_ = std::max(0, w / 2 - r);
  probe_y0_ = std::max(0, h / 2 - r);
  probe_w_ = std::min(w, w / 2 + r + 1) - probe_x0_;
  probe_h_ = std::min(h, h / 2 + r + 1) - probe_y0_;
  probe_depth_.resize(static_cast<std::size_t>(probe_w_) * probe_h_);
  for (int y = 0; y < probe_h_; ++y)
    std::copy_n(frame_.depth() + (probe_y0_ + y) * frame_.stride() + probe_x0_, probe_w_,
                probe_depth_.begin() + static_cast<std::ptrdiff_t>(y) * probe_w_);
}

float FramePath::probe(const ProbeSettings& p) const {
  return probe_focus_depth(probe_depth_.data(), probe_w_, probe_h_, probe_w_,
                           frame_.width() / 2 - probe_x0_, frame_.height() / 2 - probe_y0_, p);
}

void write_rgba8(const std::string& path, const std::uint8_t* rgba, int width, int height) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error(path + ": " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgba) || !out->close())
    throw std::runtime_error(path + ": " + out->geterror());
}

void write_exr(const std::string& path, const postfx::RgbImage& color, const engine::Frame& f) {
  const int w = color.width(), h = color.height();
  std::vector<float> px(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = &px[(static_cast<std::size_t>(y) * w + x) * 4];
      for (int c = 0; c < 3; ++c) p[c] = color.c[static_cast<std::size_t>(c)].at(x, y);
      p[3] = f.depth()[y * f.stride() + x];
    }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error(path + ": " + OIIO::geterror());
  OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B", "Z"};
  spec.alpha_channel = -1;
  spec.z_channel = 3;
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, px.data()) ||
      !out->close())
    throw std::runtime_error(path + ": " + out->geterror());
}

}  // namespace game

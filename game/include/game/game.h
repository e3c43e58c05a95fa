// The game without a window: simulation (fixed steps: input -> actions -> player, aim down
// sights, focus), and the CPU frame path (software renderer, then SIMD depth of field, then
// tone mapping to 8-bit for display). The dofgame executable adds the window and UI; the
// headless runner drives the same Game from a script.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "engine/renderer.h"
#include "engine/scene.h"
#include "game/clock.h"
#include "game/collision.h"
#include "game/focus.h"
#include "game/input.h"
#include "game/player.h"
#include "game/script.h"
#include "game/sights.h"
#include "postfx/dof.h"

namespace game {

enum class DebugView { Final, Coc, Depth, Sharp };
enum class FramePathKind { Cpu, Gl };

const char* to_string(DebugView v);
const char* to_string(FramePathKind p);

// The depth of field the player chose: a method of the postfx registry, its quality tier
// ("low", "medium", "high": the method's tier preset) and any parameters set over it.
struct DofChoice {
  std::string method = postfx::default_method().name;
  std::string quality = "medium";
  postfx::MethodParams params;  // the tier preset's values, then the player's; missing: default
  postfx::Target target = postfx::Target::Best;
  int threads = 0;
  bool operator==(const DofChoice&) const = default;
};
// A fresh choice of this method at this tier (params from the tier preset, if it has one).
// Throws std::invalid_argument on an unknown method.
DofChoice make_choice(std::string_view method, std::string_view quality = "medium");
// Moves to the tier preset of this quality, keeping the parameters it does not set.
void set_quality(DofChoice& choice, std::string_view quality);
// The post-FX settings of a choice (parameters the method does not have are left out; a
// method that draws round discs only gets the round aperture of the lens, so the player may
// switch methods under a shaped one).
postfx::DofSettings dof_settings(const DofChoice& choice, const postfx::CocSettings& coc);

struct GameSettings {
  int width = 1280, height = 720;
  int threads = 0;  // renderer and post-FX; 0: one per hardware thread
  AimTuning aim;
  float pull_time_s = 0.35f;
  float manual_focus_m = 5.0f;
  float sensor_width_mm = 36.0f;
  float max_coc_px = 24.0f;
  float exposure_ev = 0.0f;
  base::Aperture aperture;  // the lens's shape; methods that draw round discs only ignore it
  double sim_hz = 120;
  DofChoice dof;
  DebugView view = DebugView::Final;
  FramePathKind path = FramePathKind::Cpu;
  Bindings bindings;
  SightsLook sights;
};

// Applies a script's "set NAME VALUE" lines (ScriptError on an unknown name or bad value).
void apply_script_settings(const Script& script, GameSettings& settings);

// Things the player asked for this frame that are not simulation (UI, screenshot, ...).
struct Requests {
  int screenshots = 0;
  bool toggle_ui = false, toggle_path = false, next_method = false, next_view = false,
       release_cursor = false;
};

class Game {
 public:
  // Spawns at the scene's camera (standing on whatever is under it), else at the origin.
  Game(const engine::Scene& scene, const GameSettings& settings);

  // Advances the clock by elapsed seconds and runs the whole steps due. When script is
  // given, its path and events drive the input (the devices' input is still read).
  void advance(double elapsed_s, InputState& input, ScriptPlayer* script = nullptr);
  // One fixed step with these actions (tests call this directly).
  void step(const Actions& actions);
  // What the probe read under the crosshair in the last rendered frame.
  void set_crosshair_depth(float depth_m) { crosshair_m_ = depth_m; }

  engine::Camera camera() const;
  postfx::CocSettings coc() const;
  float focal_length_mm() const;
  Requests take_requests();

  GameSettings& settings() { return settings_; }
  const GameSettings& settings() const { return settings_; }
  Player& player() { return player_; }
  const Player& player() const { return player_; }
  AimDownSights& ads() { return ads_; }
  const AimDownSights& ads() const { return ads_; }
  const CollisionWorld& world() const { return world_; }
  const FixedStepClock& clock() const { return clock_; }
  double sim_time_s() const { return clock_.sim_time_s(); }
  float crosshair_depth_m() const { return crosshair_m_; }

 private:
  GameSettings settings_;
  CollisionWorld world_;
  Player player_;
  AimDownSights ads_;
  FixedStepClock clock_;
  float crosshair_m_;
  Requests requests_;
};

struct FrameTimes {
  double render_ms = 0, setup_ms = 0, raster_ms = 0, light_ms = 0;  // render: the sights too
  postfx::PassTimes dof;
  double display_ms = 0;  // tone map (or debug view) to 8-bit
  double total_ms = 0;    // the whole frame path, wall clock
};

// What the frame path switch switches: the depth of field (the CPU's SIMD chain, SimdPostFx,
// or the GL path's compute shaders, in dofgame where a GL 4.5 context exists) and, for the GL
// path, the renderer too.
class PostFxStage {
 public:
  virtual ~PostFxStage() = default;
  virtual FramePathKind kind() const = 0;
  // A stage that draws the frame itself (the GL path: GL's rasteriser) fills frame's depth,
  // its colour too when need_color (the sharp view), and times' render fields, and returns
  // true; otherwise the software renderer draws it. Such a stage's apply() then reads the frame
  // it drew, where it lies (on the GPU), and ignores the views it is given.
  virtual bool render(const engine::Camera&, const engine::RenderSettings&, engine::Frame&,
                      FrameTimes&, bool /*need_color*/) {
    return false;
  }
  // Such a stage puts the iron sights into its own copy of the frame too: the layer's colour
  // over its colour, and in the layer's rectangle the depth of frame (the sights already
  // composited into it on the CPU).
  virtual void add_sights(const SightsLayer& /*layer*/, const engine::Frame& /*frame*/) {}
  // Builds the chain for these settings when they differ from the last (method, quality,
  // parameters), else only changes the lens.
  virtual void configure(const DofChoice& choice, const postfx::CocSettings& coc) = 0;
  // times: each pass (wall clock on the CPU, GPU timer queries on GL).
  virtual void apply(const postfx::ConstRgbView& color, postfx::ConstImageView depth,
                     const postfx::RgbView& out, postfx::PassTimes* times) = 0;
  // The full-res signed CoC of the last apply (for the CoC view).
  virtual void read_coc(const postfx::ImageView& out) = 0;
  virtual std::size_t working_bytes() const = 0;
};

class SimdPostFx : public PostFxStage {
 public:
  explicit SimdPostFx(int threads) : threads_(threads) {}
  FramePathKind kind() const override { return FramePathKind::Cpu; }
  void configure(const DofChoice& choice, const postfx::CocSettings& coc) override;
  void apply(const postfx::ConstRgbView& color, postfx::ConstImageView depth,
             const postfx::RgbView& out, postfx::PassTimes* times) override;
  void read_coc(const postfx::ImageView& out) override;
  std::size_t working_bytes() const override { return dof_ ? dof_->working_bytes() : 0; }

 private:
  std::unique_ptr<postfx::DepthOfField> dof_;
  DofChoice choice_;
  int threads_;
  postfx::ConstImageView depth_;  // of the last apply: most methods keep no full-res CoC
};

// One worker thread kept for the frame's own small jobs (half the tone map), so nothing is
// started per frame.
class HelperThread {
 public:
  HelperThread();
  ~HelperThread();
  HelperThread(const HelperThread&) = delete;
  HelperThread& operator=(const HelperThread&) = delete;
  void run(std::function<void()> job);  // starts it; one job at a time
  void wait();                          // until it is done

 private:
  void loop();
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void()> job_;
  bool busy_ = false, quit_ = false;
  std::thread thread_;
};

// Software renderer (or the GL stage's), then the iron sights into the frame's colour and
// depth, then the post-FX stage of settings.path, then tone map to 8-bit for display. Buffers
// are kept between frames.
class FramePath {
 public:
  FramePath(const engine::Scene& scene, int threads);
  ~FramePath();
  // Offers the GL path's stage (dofgame does, when it has a GL 4.5 context).
  void set_gl_stage(std::unique_ptr<PostFxStage> stage) { gl_ = std::move(stage); }
  bool has(FramePathKind kind) const { return kind == FramePathKind::Cpu || gl_ != nullptr; }

  // sights_blend: how far the sights are up (AimDownSights::blend; 0: not drawn).
  // Throws std::invalid_argument when settings.path names a stage this path does not have.
  void render(const engine::Camera& camera, const GameSettings& settings,
              const postfx::CocSettings& coc, float sights_blend);
  const engine::Frame& frame() const { return frame_; }  // the sharp frame + depth, sights in
  const SightsLayer& sights() const { return sights_; }
  const postfx::RgbImage& blurred() const { return out_; }
  // Display pixels: RGBA8, sRGB, row 0 at the top.
  const std::vector<std::uint8_t>& rgba() const { return rgba_; }
  const FrameTimes& times() const { return times_; }
  std::size_t dof_working_bytes() const;
  // The crosshair probe on the last frame's scene depth, without the sights: the front
  // post's tip is the point of aim, and the probe must read what it points at.
  float probe(const ProbeSettings& probe) const;

 private:
  void keep_probe_depth();

  engine::Renderer renderer_;
  engine::Frame frame_;
  SimdPostFx cpu_;
  std::unique_ptr<PostFxStage> gl_;
  FramePathKind last_ = FramePathKind::Cpu;
  postfx::RgbImage out_;
  postfx::Plane coc_;  // the CoC view's copy
  SightsLayer sights_;
  std::vector<float> probe_depth_;  // the scene's depth around the centre, before the sights
  int probe_x0_ = 0, probe_y0_ = 0, probe_w_ = 0, probe_h_ = 0;
  std::vector<std::uint8_t> rgba_;
  FrameTimes times_;
  int threads_;
  std::unique_ptr<HelperThread> helper_;
};

// Writes an RGBA8 image as PNG (or any 8-bit format OpenImageIO knows by the extension);
// throws std::runtime_error with OpenImageIO's message.
void write_rgba8(const std::string& path, const std::uint8_t* rgba, int width, int height);
// Linear RGB + depth (channel Z) as float EXR.
void write_exr(const std::string& path, const postfx::RgbImage& color, const engine::Frame& depth);

}  // namespace game

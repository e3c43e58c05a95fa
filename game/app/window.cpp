#include "window.h"

#include "game/window_input.h"
#include "gl_stage.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>

namespace gamewin {
namespace {

// The colour behind everything; the smoke test checks a screenshot is not all this.
constexpr float kClear[3] = {0.25f, 0.0f, 0.25f};

std::optional<game::Key> key_of_glfw(int key) {
  switch (key) {
    case GLFW_KEY_W: return game::Key::W;
    case GLFW_KEY_A: return game::Key::A;
    case GLFW_KEY_S: return game::Key::S;
    case GLFW_KEY_D: return game::Key::D;
    case GLFW_KEY_SPACE: return game::Key::Space;
    case GLFW_KEY_LEFT_SHIFT:
    case GLFW_KEY_RIGHT_SHIFT: return game::Key::Shift;
    case GLFW_KEY_LEFT_CONTROL:
    case GLFW_KEY_RIGHT_CONTROL: return game::Key::Ctrl;
    case GLFW_KEY_F: return game::Key::F;
    case GLFW_KEY_F1: return game::Key::F1;
    case GLFW_KEY_F12: return game::Key::F12;
    case GLFW_KEY_G: return game::Key::G;
    case GLFW_KEY_M: return game::Key::M;
    case GLFW_KEY_V: return game::Key::V;
    case GLFW_KEY_ESCAPE: return game::Key::Escape;
    default: return std::nullopt;
  }
}

// GLFW's gamepad buttons (its GLFWgamepadstate.buttons order) as the game's keys; the Guide
// button is the system's.
constexpr std::pair<int, game::Key> kPadButtons[] = {
    {GLFW_GAMEPAD_BUTTON_A, game::Key::PadA},
    {GLFW_GAMEPAD_BUTTON_B, game::Key::PadB},
    {GLFW_GAMEPAD_BUTTON_X, game::Key::PadX},
    {GLFW_GAMEPAD_BUTTON_Y, game::Key::PadY},
    {GLFW_GAMEPAD_BUTTON_LEFT_BUMPER, game::Key::PadLeftBumper},
    {GLFW_GAMEPAD_BUTTON_RIGHT_BUMPER, game::Key::PadRightBumper},
    {GLFW_GAMEPAD_BUTTON_BACK, game::Key::PadBack},
    {GLFW_GAMEPAD_BUTTON_START, game::Key::PadStart},
    {GLFW_GAMEPAD_BUTTON_LEFT_THUMB, game::Key::PadLeftStick},
    {GLFW_GAMEPAD_BUTTON_RIGHT_THUMB, game::Key::PadRightStick},
    {GLFW_GAMEPAD_BUTTON_DPAD_UP, game::Key::PadUp},
    {GLFW_GAMEPAD_BUTTON_DPAD_RIGHT, game::Key::PadRight},
    {GLFW_GAMEPAD_BUTTON_DPAD_DOWN, game::Key::PadDown},
    {GLFW_GAMEPAD_BUTTON_DPAD_LEFT, game::Key::PadLeft},
};

// The first connected joystick GLFW knows as a gamepad (its SDL-style mapping), read each
// frame into the same InputState as the keys. Only changes are passed on, so a script's
// pad presses and axes are not overwritten by a pad lying idle.
struct Gamepad {
  GLFWgamepadstate last{};
  bool connected = false;
  std::string name;

  void poll(game::InputState& input) {
    GLFWgamepadstate now{};
    int jid = GLFW_JOYSTICK_1;
    for (; jid <= GLFW_JOYSTICK_LAST; ++jid)
      if (glfwJoystickIsGamepad(jid) && glfwGetGamepadState(jid, &now)) break;
    if (jid > GLFW_JOYSTICK_LAST) {
      now = GLFWgamepadstate{};  // unplugged: everything released and centred
      if (!connected) return;
      connected = false;
      name.clear();
    } else if (!connected) {
      connected = true;
      const char* n = glfwGetGamepadName(jid);
      name = n ? n : "gamepad";
      // GLFW reports a released trigger as -1; a fresh pad starts from there.
      last.axes[GLFW_GAMEPAD_AXIS_LEFT_TRIGGER] = last.axes[GLFW_GAMEPAD_AXIS_RIGHT_TRIGGER] = -1;
    }
    for (const auto& [button, key] : kPadButtons) {
      const auto b = static_cast<std::size_t>(button);
      if (now.buttons[b] == last.buttons[b]) continue;
      if (now.buttons[b] == GLFW_PRESS)
        input.press(key);
      else
        input.release(key);
    }
    // Sticks as GLFW gives them (y down); triggers from GLFW's -1..1 to the game's 0..1.
    const std::pair<int, game::Axis> axes[] = {
        {GLFW_GAMEPAD_AXIS_LEFT_X, game::Axis::LeftX},
        {GLFW_GAMEPAD_AXIS_LEFT_Y, game::Axis::LeftY},
        {GLFW_GAMEPAD_AXIS_RIGHT_X, game::Axis::RightX},
        {GLFW_GAMEPAD_AXIS_RIGHT_Y, game::Axis::RightY},
        {GLFW_GAMEPAD_AXIS_LEFT_TRIGGER, game::Axis::LeftTrigger},
        {GLFW_GAMEPAD_AXIS_RIGHT_TRIGGER, game::Axis::RightTrigger}};
    for (const auto& [glfw_axis, axis] : axes) {
      const auto a = static_cast<std::size_t>(glfw_axis);
      if (now.axes[a] == last.axes[a] && connected) continue;
      const bool trigger = axis == game::Axis::LeftTrigger || axis == game::Axis::RightTrigger;
      float v = now.axes[a];
      if (trigger) v = connected ? 0.5f * (v + 1) : 0.0f;
      input.set_axis(axis, v);
    }
    last = now;
  }
};

struct App {
  game::InputState input;
  Gamepad pad;
  game::MouseLook look;  // pointer capture, focus
  GLFWwindow* window = nullptr;

  void capture(bool on) {
    look.capture(on);
    glfwSetInputMode(window, GLFW_CURSOR, on ? GLFW_CURSOR_DISABLED : GLFW_CURSOR_NORMAL);
    if (on && glfwRawMouseMotionSupported())
      glfwSetInputMode(window, GLFW_RAW_MOUSE_MOTION, GLFW_TRUE);
  }
};

App* app_of(GLFWwindow* w) {
  return static_cast<App*>(glfwGetWindowUserPointer(w));
}

void on_key(GLFWwindow* w, int key, int, int action, int) {
  App& app = *app_of(w);
  const auto k = key_of_glfw(key);
  if (!k) return;
  // Releases always count, or a key held while the panel took the keyboard would stick.
  if (action == GLFW_RELEASE) app.input.release(*k);
  // Typing into the panel is not playing.
  const bool panel_typing =
      ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard && !app.look.captured();
  if (action == GLFW_PRESS && !panel_typing) app.input.press(*k);
}

void on_mouse_button(GLFWwindow* w, int button, int action, int) {
  App& app = *app_of(w);
  const game::Key k = button == GLFW_MOUSE_BUTTON_RIGHT  ? game::Key::MouseRight
                      : button == GLFW_MOUSE_BUTTON_LEFT ? game::Key::MouseLeft
                                                         : game::Key::Count;
  if (k != game::Key::Count && action == GLFW_RELEASE) app.input.release(k);
  if (!app.look.captured()) {
    // With the mouse free, a click on the scene (not the panel) takes it back for looking.
    if (action == GLFW_PRESS && !ImGui::GetIO().WantCaptureMouse) app.capture(true);
    return;
  }
  if (k != game::Key::Count && action == GLFW_PRESS) app.input.press(k);
}

void on_cursor(GLFWwindow* w, double x, double y) {
  App& app = *app_of(w);
  app.look.cursor(x, y, app.input);
}

// Alt-Tab and the like: the mouse is freed and held keys let go (game::MouseLook::focus).
void on_focus(GLFWwindow* w, int focused) {
  App& app = *app_of(w);
  app.look.focus(focused != 0, app.input);
  if (!focused) glfwSetInputMode(w, GLFW_CURSOR, GLFW_CURSOR_NORMAL);
}

void on_scroll(GLFWwindow* w, double, double dy) {
  App& app = *app_of(w);
  if (!app.look.captured() && ImGui::GetIO().WantCaptureMouse) return;
  app.input.add_scroll(static_cast<float>(dy));
}

// A running mean that forgets: steady numbers on screen from jittery frames.
struct Smoothed {
  double value = 0;
  bool primed = false;
  void add(double v) {
    value = primed ? value + 0.08 * (v - value) : v;
    primed = true;
  }
};

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// From the hip, a small cross over the frame (a mark on the screen, not a thing in the
// world), fading as the iron sights come up; the sights themselves are in the frame, drawn
// before the depth of field (game/src/sights.cpp).
void draw_crosshair(ImDrawList* dl, ImVec2 size, float blend) {
  if (blend >= 0.5f) return;
  const ImVec2 c(size.x * 0.5f, size.y * 0.5f);
  const float u = size.y / 720.0f;  // sizes in 720p pixels
  const ImU32 col = IM_COL32(255, 255, 255, static_cast<int>(200 * (1 - 2 * blend)));
  for (int s = -1; s <= 1; s += 2) {
    dl->AddLine({c.x + s * 4 * u, c.y}, {c.x + s * 12 * u, c.y}, col, 1.5f * u);
    dl->AddLine({c.x, c.y + s * 4 * u}, {c.x, c.y + s * 12 * u}, col, 1.5f * u);
  }
}

bool save_screenshot(const std::string& path, int width, int height) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  // GL's rows go bottom-up; files go top-down. The window has no meaningful alpha.
  std::vector<std::uint8_t> flipped(px.size());
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(px.data() + (height - 1 - y) * row, row, flipped.data() + y * row);
  for (std::size_t i = 3; i < flipped.size(); i += 4) flipped[i] = 255;
  try {
    const auto parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    game::write_rgba8(path, flipped.data(), width, height);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dofgame: screenshot failed: %s\n", e.what());
    return false;
  }
  std::printf("dofgame: screenshot %s (%dx%d)\n", path.c_str(), width, height);
  return true;
}

template <class E>
bool combo(const char* label, E& value, std::initializer_list<std::pair<E, const char*>> items) {
  const char* current = "?";
  for (const auto& [v, name] : items)
    if (v == value) current = name;
  bool changed = false;
  if (ImGui::BeginCombo(label, current)) {
    for (const auto& [v, name] : items)
      if (ImGui::Selectable(name, v == value)) {
        value = v;
        changed = true;
      }
    ImGui::EndCombo();
  }
  return changed;
}

// The aperture's shape, for the methods that draw it; the others say that they cannot.
void aperture_widgets(game::GameSettings& s) {
  const postfx::MethodInfo* m = postfx::find_method(s.dof.method);
  if (!m) return;
  if (!m->shapes_aperture) {
    ImGui::TextDisabled("%s draws round discs only (aperture blades: layered)", m->name.c_str());
    return;
  }
  int blades = s.aperture.blades;
  if (ImGui::SliderInt("aperture blades", &blades, 0, 16, blades == 0 ? "round" : "%d")) {
    if (blades == 1) blades = s.aperture.blades == 0 ? 3 : 0;  // 1 and 2 are no polygon
    if (blades == 2) blades = s.aperture.blades >= 3 ? 0 : 3;
    s.aperture.blades = blades;
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("0 a circle, 3..16 a regular polygon (a flat side right at rotation 0)");
  ImGui::BeginDisabled(s.aperture.blades == 0);
  ImGui::SliderFloat("aperture rotation", &s.aperture.rotation_deg, 0.0f, 360.0f, "%.0f deg");
  ImGui::EndDisabled();
  ImGui::SliderFloat("aperture ratio", &s.aperture.ratio, 1.0f, 4.0f, "%.2f");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("anamorphic: the aperture squeezed horizontally");
}

// The same choice on another method: its tier preset at the current quality.
game::DofChoice method_choice(const game::DofChoice& from, const std::string& method) {
  game::DofChoice c = game::make_choice(method, from.quality);
  c.target = from.target;
  c.threads = from.threads;
  return c;
}

// The method combo from the registry, one widget per parameter of the current method (int
// slider, checkbox or float slider, in the parameter's range), and the quality tier.
void method_widgets(game::DofChoice& choice) {
  if (ImGui::BeginCombo("method (M)", choice.method.c_str())) {
    for (const postfx::MethodInfo* m : postfx::methods())
      if (ImGui::Selectable(m->name.c_str(), m->name == choice.method))
        choice = method_choice(choice, m->name);
    ImGui::EndCombo();
  }
  const postfx::MethodInfo* m = postfx::find_method(choice.method);
  if (!m) return;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", m->summary.c_str());
  for (const postfx::ParamSpec& p : m->params) {
    const double v = postfx::param_value(*m, choice.params, p.name);
    switch (p.kind) {
      case postfx::ParamKind::Integer:
      case postfx::ParamKind::OddInteger: {
        int i = static_cast<int>(v);
        const int lo = static_cast<int>(p.min), hi = static_cast<int>(p.max);
        if (ImGui::SliderInt(p.name.c_str(), &i, lo, hi)) {
          if (p.kind == postfx::ParamKind::OddInteger && i % 2 == 0)
            i = i + 1 <= hi ? i + 1 : i - 1;
          choice.params[p.name] = i;
        }
        break;
      }
      case postfx::ParamKind::Switch: {
        bool on = v != 0;
        if (ImGui::Checkbox(p.name.c_str(), &on)) choice.params[p.name] = on ? 1 : 0;
        break;
      }
      case postfx::ParamKind::Number: {
        // The range is (min, max]: the slider starts a hair above min.
        float f = static_cast<float>(v);
        const float lo = std::nextafter(static_cast<float>(p.min), static_cast<float>(p.max));
        if (ImGui::SliderFloat(p.name.c_str(), &f, lo, static_cast<float>(p.max), "%.3f"))
          choice.params[p.name] = f;
        break;
      }
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", p.help.c_str());
  }
  if (ImGui::BeginCombo("quality", choice.quality.c_str())) {
    for (const char* tier : {"low", "medium", "high"}) {
      const postfx::Preset* preset = postfx::find_tier(*m, tier);
      ImGui::BeginDisabled(!preset);
      if (ImGui::Selectable(tier, choice.quality == tier)) game::set_quality(choice, tier);
      ImGui::EndDisabled();
      if (preset && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", preset->name.c_str());
    }
    ImGui::EndCombo();
  }
}

}  // namespace

bool display_available(std::string& why) {
  const char* x = std::getenv("DISPLAY");
  const char* wl = std::getenv("WAYLAND_DISPLAY");
  if ((!x || !*x) && (!wl || !*wl)) {
    why = "DISPLAY is not set";
    return false;
  }
  if (!glfwInit()) {
    const char* desc = nullptr;
    glfwGetError(&desc);
    why = desc ? desc : "GLFW could not start";
    return false;
  }
  return true;
}

int run_window(const engine::Scene& scene, const game::GameSettings& initial,
               const game::Script* script, const WindowOptions& options) {
  glfwSetErrorCallback([](int code, const char* desc) {
    std::fprintf(stderr, "dofgame: GLFW %d: %s\n", code, desc);
  });
  if (!glfwInit()) return 1;
  App app;
  // GL 4.5 core for the GL path's compute shaders; any GL will do for the CPU path alone.
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  app.window = glfwCreateWindow(initial.width, initial.height, "dofgame", nullptr, nullptr);
  const bool core45 = app.window != nullptr;
  if (!app.window) {
    glfwDefaultWindowHints();
    app.window = glfwCreateWindow(initial.width, initial.height, "dofgame", nullptr, nullptr);
  }
  if (!app.window) {
    std::fprintf(stderr, "dofgame: error: cannot open a %dx%d window with OpenGL\n", initial.width,
                 initial.height);
    glfwTerminate();
    return 1;
  }
  glfwSetWindowUserPointer(app.window, &app);
  glfwMakeContextCurrent(app.window);
  bool vsync = options.vsync;
  glfwSwapInterval(vsync ? 1 : 0);
  glfwSetKeyCallback(app.window, on_key);
  glfwSetMouseButtonCallback(app.window, on_mouse_button);
  glfwSetCursorPosCallback(app.window, on_cursor);
  glfwSetScrollCallback(app.window, on_scroll);
  glfwSetWindowFocusCallback(app.window, on_focus);  // before ImGui's, which chains to it

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini dropped in the working directory
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(app.window, true);  // chains to the callbacks above
  ImGui_ImplOpenGL3_Init(core45 ? "#version 410 core" : "#version 130");
  app.capture(true);

  game::Game game(scene, initial);
  game::FramePath cpu(scene, initial.threads);
  std::string gl_why = "no GL 4.5 core context";
  if (core45) {
    if (auto stage = make_gl_stage(scene, gl_why)) cpu.set_gl_stage(std::move(stage));
  }
  if (!cpu.has(game::FramePathKind::Gl)) {
    if (initial.path == game::FramePathKind::Gl)
      std::fprintf(stderr, "dofgame: GL path unavailable (%s): using the CPU path\n",
                   gl_why.c_str());
    game.settings().path = game::FramePathKind::Cpu;
  }
  std::optional<game::ScriptPlayer> player;
  if (script) {
    game::apply_script_settings(*script, game.settings());
    player.emplace(*script);
  }

  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  int tex_w = 0, tex_h = 0;
  // The frame reaches the window by a framebuffer blit from this texture, not as a textured
  // quad through the UI's blending shader: on Mesa's llvmpipe (no GPU) that took the atrium
  // at 1280x720 from about 39.6 to 43.7 fps in the window.
  GLuint frame_fbo = 0;
  glGenFramebuffers(1, &frame_fbo);

  bool ui_visible = true;
  int screenshot_count = 0;
  std::string message;
  Smoothed fps_dt, path_ms, render_ms, setup_ms, raster_ms, light_ms, disp_ms, upload_ms;
  std::map<std::string, Smoothed> pass_ms;  // by pass name: whatever passes the method has
  using Clock = std::chrono::steady_clock;
  auto last = Clock::now(), first_frame = last;
  long frames = 0;
  int rc = 0;

  while (!glfwWindowShouldClose(app.window)) {
    glfwPollEvents();
    app.pad.poll(app.input);
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(app.window, &fb_w, &fb_h);
    const game::RenderSize size = game::render_size_for(fb_w, fb_h);
    if (!size.render || glfwGetWindowAttrib(app.window, GLFW_ICONIFIED)) {
      // Minimised (its framebuffer may be 0x0): nothing to draw into. Sleep until something
      // happens; the game's clock stops, so restoring it brings no catch-up burst.
      glfwWaitEventsTimeout(0.1);
      last = Clock::now();
      continue;
    }
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - last).count();
    last = now;
    if (frames > 0) fps_dt.add(elapsed);
    if (frames == 0) first_frame = now;
    // The first frame's clock starts now: loading and start-up are not game time.
    game.advance(frames == 0 ? 0.0 : elapsed, app.input, player ? &*player : nullptr);
    const game::Requests req = game.take_requests();
    game::GameSettings& s = game.settings();
    if (req.toggle_ui) ui_visible = !ui_visible;
    if (req.release_cursor) app.capture(false);
    if (req.next_method) s.dof = method_choice(s.dof, postfx::next_method(s.dof.method).name);
    if (req.next_view) s.view = static_cast<game::DebugView>((static_cast<int>(s.view) + 1) % 4);
    if (req.toggle_path) {
      if (cpu.has(game::FramePathKind::Gl))
        s.path =
            s.path == game::FramePathKind::Cpu ? game::FramePathKind::Gl : game::FramePathKind::Cpu;
      else
        message = "GL path unavailable: " + gl_why;
    }

    s.width = size.width;  // the window's native size, down to 1x1
    s.height = size.height;
    cpu.render(game.camera(), s, game.coc(), game.ads().blend());
    game.set_crosshair_depth(cpu.probe(game.ads().probe()));
    const game::FrameTimes& t = cpu.times();

    const auto upload_start = Clock::now();
    const int w = cpu.frame().width(), h = cpu.frame().height();
    glBindTexture(GL_TEXTURE_2D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (w != tex_w || h != tex_h) {
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   cpu.rgba().data());
      tex_w = w;
      tex_h = h;
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, cpu.rgba().data());
    }
    upload_ms.add(std::chrono::duration<double, std::milli>(Clock::now() - upload_start).count());
    path_ms.add(t.total_ms);
    render_ms.add(t.render_ms);
    setup_ms.add(t.setup_ms);
    raster_ms.add(t.raster_ms);
    light_ms.add(t.light_ms);
    for (const postfx::PassTime& p : t.dof.passes) pass_ms[p.name].add(p.ms);
    disp_ms.add(t.display_ms);

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImDrawList* bg = ImGui::GetBackgroundDrawList();
    draw_crosshair(bg, display, game.ads().blend());

    if (ui_visible) {
      ImGui::SetNextWindowPos({10, 10}, ImGuiCond_FirstUseEver);
      ImGui::SetNextWindowBgAlpha(0.8f);
      ImGui::Begin("Depth of field (F1 hides)", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
      const double fps = fps_dt.value > 0 ? 1.0 / fps_dt.value : 0.0;
      ImGui::Text("%.1f fps, frame %.2f ms (frame path %.2f ms)", fps, fps_dt.value * 1000,
                  path_ms.value);
      if (ImGui::CollapsingHeader("Time per pass", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::Text("render      %6.2f ms (set-up %.2f, raster %.2f, light %.2f)", render_ms.value,
                    setup_ms.value, raster_ms.value, light_ms.value);
        for (const postfx::PassTime& p : t.dof.passes)
          ImGui::Text("%-11s %6.2f ms", p.name.c_str(), pass_ms[p.name].value);
        ImGui::Text("tone map    %6.2f ms, upload %.2f ms", disp_ms.value, upload_ms.value);
      }
      const glm::vec3 p = game.player().eye(), d = game.player().forward();
      ImGui::Text("camera (%.2f, %.2f, %.2f) looking (%.2f, %.2f, %.2f)", p.x, p.y, p.z, d.x, d.y,
                  d.z);
      bool flying = game.player().flying();
      if (ImGui::Checkbox("fly (F)", &flying)) game.player().set_flying(flying);
      ImGui::SameLine();
      ImGui::Text("%dx%d, %s", w, h, postfx::to_string(postfx::best_target()));
      if (app.pad.connected)
        ImGui::Text("gamepad: %s (dead zone %.2f)", app.pad.name.c_str(), s.bindings.pad.dead_zone);

      ImGui::Separator();
      ImGui::TextUnformatted("Method");
      method_widgets(s.dof);
      aperture_widgets(s);
      combo("view (V)", s.view,
            {{game::DebugView::Final, "final"},
             {game::DebugView::Coc, "CoC"},
             {game::DebugView::Depth, "depth"},
             {game::DebugView::Sharp, "sharp (no DoF)"}});
      int path = static_cast<int>(s.path);
      ImGui::RadioButton("CPU path (G)", &path, 0);
      ImGui::SameLine();
      const bool have_gl = cpu.has(game::FramePathKind::Gl);
      ImGui::BeginDisabled(!have_gl);
      ImGui::RadioButton(have_gl ? "GL path (render + DoF in GL)" : "GL path (unavailable)", &path,
                         1);
      ImGui::EndDisabled();
      s.path = static_cast<game::FramePathKind>(path);
      if (ImGui::Checkbox("vsync", &vsync)) glfwSwapInterval(vsync ? 1 : 0);

      ImGui::Separator();
      ImGui::TextUnformatted("Lens");
      const float aspect = static_cast<float>(w) / static_cast<float>(h);
      const postfx::CocSettings lens = game.coc();
      ImGui::Text("focus %.2f m (target %.2f m, crosshair %.2f m)%s", lens.lens.focus_m,
                  game.ads().target_focus_m(), game.crosshair_depth_m(),
                  game.ads().aiming() ? ", aiming" : "");
      ImGui::Text("focal length %.1f mm, f/%.2f, sensor %.0f mm", lens.lens.focal_length_mm,
                  lens.lens.f_number, s.sensor_width_mm);
      float manual = game.ads().manual_focus_m();
      if (ImGui::SliderFloat("manual focus (wheel, RB + right stick)", &manual, 0.3f, 200.0f,
                             "%.2f m", ImGuiSliderFlags_Logarithmic))
        game.ads().set_manual_focus(manual);
      float hip_focal =
          game::focal_length_mm(s.aim.hip_fov_y_deg * 3.14159265f / 180, s.sensor_width_mm, aspect);
      if (ImGui::SliderFloat("focal length (hip)", &hip_focal, 8.0f, 200.0f, "%.1f mm",
                             ImGuiSliderFlags_Logarithmic))
        s.aim.hip_fov_y_deg =
            game::fov_y_rad_of(hip_focal, s.sensor_width_mm, aspect) * 180 / 3.14159265f;
      ImGui::SliderFloat("f-number (hip)", &s.aim.hip_f_number, 1.0f, 22.0f, "f/%.1f",
                         ImGuiSliderFlags_Logarithmic);
      ImGui::SliderFloat("f-number (aiming)", &s.aim.aim_f_number, 1.0f, 22.0f, "f/%.1f",
                         ImGuiSliderFlags_Logarithmic);
      ImGui::SliderFloat("zoom (aiming)", &s.aim.zoom, 1.0f, 6.0f, "%.2fx");
      ImGui::SliderFloat("focus pull time", &s.pull_time_s, 0.02f, 2.0f, "%.2f s",
                         ImGuiSliderFlags_Logarithmic);
      ImGui::SliderFloat("max CoC", &s.max_coc_px, 4.0f, 64.0f, "%.0f px");
      ImGui::SliderFloat("exposure", &s.exposure_ev, -4.0f, 4.0f, "%.1f EV");
      ImGui::Text("DoF working memory %.1f MB, peak RSS %.0f MiB",
                  static_cast<double>(cpu.dof_working_bytes()) / 1e6, peak_rss_mib());
      if (!message.empty()) ImGui::TextWrapped("%s", message.c_str());
      if (!app.look.captured()) ImGui::TextDisabled("mouse free: click the scene to look");
      ImGui::End();
    }
    ImGui::Render();
    glViewport(0, 0, fb_w, fb_h);
    glClearColor(kClear[0], kClear[1], kClear[2], 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (w > 0 && h > 0) {
      // The frame is the framebuffer's size (render_size_for), so the blit copies pixel for
      // pixel; the frame's row 0 is its top, the window's the bottom, so it turns it over.
      glBindFramebuffer(GL_READ_FRAMEBUFFER, frame_fbo);
      glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
      glBlitFramebuffer(0, 0, w, h, 0, fb_h, fb_w, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    }
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    for (int i = 0; i < req.screenshots; ++i) {
      std::string file = options.screenshot_path;
      if (file.empty() || screenshot_count > 0) {
        char name[64];
        std::snprintf(name, sizeof name, "screenshot_%d.png", screenshot_count);
        file = file.empty() ? std::string("out/") + name
                            : (std::filesystem::path(file).parent_path() / name).string();
      }
      ++screenshot_count;
      if (!save_screenshot(file, fb_w, fb_h)) rc = 1;
    }
    glfwSwapBuffers(app.window);
    ++frames;
    if (player && player->finished(game.sim_time_s())) break;
  }
  const double played_s = std::chrono::duration<double>(Clock::now() - first_frame).count();
  std::printf("dofgame: %ld frames in %.1f s: %.1f fps (window, UI and upload included)\n", frames,
              played_s, frames > 1 ? (frames - 1) / played_s : 0.0);
  cpu.set_gl_stage(nullptr);  // its GL objects go while the context still exists
  glDeleteFramebuffers(1, &frame_fbo);
  glDeleteTextures(1, &texture);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(app.window);
  glfwTerminate();
  return rc;
}

}  // namespace gamewin

// dofgame: the game sample. A first-person walk through a scene with depth of field, aim
// down sights on the right mouse button, and a Dear ImGui panel; or, with --headless (or no
// display), the same game driven by a script, writing frames and a timing CSV.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "game/game.h"
#include "game/headless.h"
#include "gl_stage.h"
#include "postfx/methods.h"
#include "window.h"

namespace {

const char* kUsage =
    "usage: dofgame [--scene NAME|FILE] [--script FILE] [--width W --height H] [flags]\n"
    "       dofgame --headless --scene SCENE --script FILE --out DIR [--width W --height H]\n"
    "\n"
    "A first-person game sample with real-time depth of field, rendered on the CPU.\n"
    "\n"
    "Scene and run:\n"
    "  --scene NAME|FILE    teapots, atrium, bokeh, fence (the generated scenes) or a .glb/.gltf\n"
    "                       file (default: atrium)\n"
    "  --allow-outside-paths let the scene's buffer and image URIs leave its folder ('..',\n"
    "                       absolute paths, file: URIs; refused by default)\n"
    "  --script FILE        scripted camera path and input (see assets/game/*.txt); in a window\n"
    "                       the game plays it in real time and quits at its end\n"
    "  --width W --height H render size, pixels (default 1280 x 720)\n"
    "  --threads N          render and post-FX threads, 0 = one per hardware thread (default 0)\n"
    "  --headless           no window: play the script (default assets/game/walk_atrium.txt)\n"
    "                       in simulated time, writing frames and timing.csv; also what\n"
    "                       happens when no display can be opened\n"
    "  --out DIR            headless output folder (default out/game)\n"
    "  --format png|exr     headless frames: tone-mapped PNG or linear EXR with depth Z (png)\n"
    "  --frame-every N      headless: write one frame in N, 0 = none, timings only (1)\n"
    "  --soak SECONDS       (headless) play the script again and again for this long (wall\n"
    "                       clock) and check resident memory stays flat: exit 1 when it grows\n"
    "                       more than --soak-max-growth MIB (8) from a tenth into the run\n"
    "                       (the first lap over) to the end\n"
    "  --screenshot FILE    where screenshots go (F12 or a script's 'screenshot'); default\n"
    "                       out/screenshot_<n>.png\n"
    "  --vsync | --no-vsync wait for the display's refresh or render as fast as possible\n"
    "                       (default --no-vsync)\n"
    "  --path cpu|gl        depth of field on the CPU (SIMD) or the GL path (GL 4.5 compute\n"
    "                       shaders; headless through EGL); G switches while playing (cpu)\n"
    "\n"
    "Lens and depth of field:\n"
    "  --method NAME        the blur, one of those below (default: layered)\n"
    "  --quality low|medium|high  the method's preset of that tier (medium)\n"
    "  --PARAMETER VALUE    a parameter of the method, over the tier's (those below)\n"
    "  --fov DEG            vertical field of view from the hip (60)\n"
    "  --zoom X             aiming narrows tan(fov/2) by this (2)\n"
    "  --f-number N         aperture from the hip (8); --aim-f-number N aiming (1.4)\n"
    "  --focus M            manual focus distance, metres (5)\n"
    "  --pull-time S        focus pull time when aiming, seconds (0.35)\n"
    "  --pad-dead-zone X    gamepad sticks: the share of their travel that does nothing (0.15)\n"
    "  --aperture-blades N  aperture shape: 0 a circle, 3..16 blades (Blender's layout); with\n"
    "  --aperture-rotation DEG and --aperture-ratio R (anamorphic squeeze, 1..4); only the\n"
    "                       methods that shape their discs (layered) draw it\n"
    "\n"
    "Controls: WASD move, mouse look, Shift sprint, Space jump (fly: up), Ctrl fly down, F walk "
    "or\n"
    "fly, right mouse aim down sights, wheel focus (not aiming), M method, V debug view\n"
    "(final, CoC, depth, sharp), G CPU or GL path, F1 hide the UI, F12 screenshot, Esc free the\n"
    "mouse for the UI (click the scene to look again).\n"
    "Gamepad (GLFW's gamepad mappings): left stick move, right stick look (past the dead zone,\n"
    "squared: fine near the centre), left trigger aim down sights (pulled part way, part way:\n"
    "the zoom and aperture follow it), right bumper held + right stick up/down focus by hand,\n"
    "A jump (fly: up), B fly down, left stick pressed sprint, Y walk or fly, X method, d-pad\n"
    "up view, d-pad right CPU or GL path, Start hide the UI, Back screenshot.\n";

// The methods and their parameters from the postfx registry, for --help.
std::string method_help() {
  std::string out = "\nMethods (--method) and their parameters:\n";
  for (const postfx::MethodInfo* m : postfx::methods()) {
    out += "  " + m->name + ": " + m->summary + "\n";
    for (const postfx::ParamSpec& p : m->params) {
      const bool sw = p.kind == postfx::ParamKind::Switch;
      std::string flag = "    --" + std::string(sw && p.default_value != 0 ? "no-" : "") + p.name +
                         (sw                                    ? ""
                          : p.kind == postfx::ParamKind::Number ? " X"
                                                                : " N");
      flag.resize(std::max<std::size_t>(flag.size() + 1, 25), ' ');
      char def[32];
      std::snprintf(def, sizeof def, "%g", p.default_value);
      out += flag +
             (sw ? (p.default_value != 0 ? "turn off: " : "turn on: ") + p.help
                 : p.help + " (" + def + ")") +
             "\n";
    }
    std::string tiers;
    for (const char* tier : {"low", "medium", "high"})
      if (const postfx::Preset* t = postfx::find_tier(*m, tier))
        tiers += std::string(tiers.empty() ? "" : ", ") + tier + " " + t->name;
    if (!tiers.empty()) out += "    quality: " + tiers + "\n";
  }
  return out;
}

// A method parameter's flag: a switch on by default is offered as --no-NAME.
std::string param_flag(const postfx::ParamSpec& p) {
  return p.kind == postfx::ParamKind::Switch && p.default_value != 0 ? "no-" + p.name : p.name;
}

[[noreturn]] void usage_error(const std::string& what) {
  std::fprintf(stderr, "dofgame: error: %s (dofgame --help lists the flags)\n", what.c_str());
  std::exit(2);
}

struct Flags {
  std::map<std::string, std::string> values;
  bool has(const std::string& k) const { return values.count(k) != 0; }
  std::string text(const std::string& k, const std::string& fallback) const {
    const auto it = values.find(k);
    return it == values.end() ? fallback : it->second;
  }
  double number(const std::string& k, double fallback, double lo, double hi) const {
    if (!has(k)) return fallback;
    const std::string& v = values.at(k);
    try {
      std::size_t used = 0;
      const double d = std::stod(v, &used);
      if (used != v.size() || !(d >= lo && d <= hi)) throw std::invalid_argument(v);
      return d;
    } catch (const std::exception&) {
      char range[96];
      std::snprintf(range, sizeof range, "%g..%g", lo, hi);
      usage_error("--" + k + " wants a number in " + range + ", not '" + v + "'");
    }
  }
};

Flags parse_flags(int argc, char** argv) {
  std::vector<std::string> kValued = {"scene",      "script",   "width",        "height",
                                      "threads",    "out",      "format",       "frame-every",
                                      "screenshot", "method",   "quality",      "fov",
                                      "zoom",       "f-number", "aim-f-number", "focus",
                                      "pull-time",  "path",     "soak",         "soak-max-growth"};
  kValued.push_back("pad-dead-zone");
  for (const char* aperture : {"aperture-blades", "aperture-rotation", "aperture-ratio"})
    kValued.push_back(aperture);
  std::vector<std::string> kSwitches = {"headless", "vsync", "no-vsync", "help",
                                        "allow-outside-paths"};
  for (const postfx::MethodInfo* m : postfx::methods())
    for (const postfx::ParamSpec& p : m->params)
      (p.kind == postfx::ParamKind::Switch ? kSwitches : kValued).push_back(param_flag(p));
  Flags f;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h") a = "--help";
    if (a.rfind("--", 0) != 0) usage_error("unexpected argument '" + a + "'");
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name.resize(eq);
    }
    const bool valued = std::find(kValued.begin(), kValued.end(), name) != kValued.end();
    const bool sw = std::find(kSwitches.begin(), kSwitches.end(), name) != kSwitches.end();
    if (!valued && !sw) usage_error("unknown flag '--" + name + "'");
    if (valued && !inline_value) {
      if (i + 1 >= argc) usage_error("--" + name + " needs a value");
      value = argv[++i];
    }
    if (sw && inline_value) usage_error("--" + name + " takes no value");
    f.values[name] = value;
  }
  return f;
}

std::string scene_file(const std::string& scene) {
  for (const char* known : {"teapots", "atrium", "bokeh", "fence"})
    if (scene == known) return std::string(BOKEH_SCENE_DIR) + "/" + scene + ".glb";
  return scene;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux reports KiB
}

game::GameSettings settings_from(const Flags& f) {
  game::GameSettings s;
  s.width = static_cast<int>(f.number("width", 1280, 1, 8192));
  s.height = static_cast<int>(f.number("height", 720, 1, 8192));
  s.threads = static_cast<int>(f.number("threads", 0, 0, 256));
  const postfx::MethodInfo* method = postfx::find_method(f.text("method", s.dof.method));
  if (!method)
    usage_error("--method must be " + postfx::method_names() + ", not '" + f.text("method", "") +
                "'");
  const std::string quality = f.text("quality", "medium");
  if (quality != "low" && quality != "medium" && quality != "high")
    usage_error("--quality must be low, medium or high, not '" + quality + "'");
  s.dof = game::make_choice(method->name, quality);
  // The method's own flags over its tier preset; another method's flag is a mistake.
  for (const postfx::MethodInfo* m : postfx::methods())
    for (const postfx::ParamSpec& p : m->params)
      if (m != method && f.has(param_flag(p)) && !postfx::find_param(*method, p.name))
        usage_error("--" + param_flag(p) + " is a flag of " + m->name + ", not of " + method->name +
                    " (give --method " + m->name + ")");
  for (const postfx::ParamSpec& p : method->params) {
    const std::string flag = param_flag(p);
    if (!f.has(flag)) continue;
    if (p.kind == postfx::ParamKind::Switch) {
      s.dof.params[p.name] = p.default_value != 0 ? 0 : 1;
      continue;
    }
    const double v = f.number(flag, p.default_value, p.min, p.max);
    const bool whole = p.kind != postfx::ParamKind::Number;
    if ((whole && v != std::floor(v)) ||
        (p.kind == postfx::ParamKind::OddInteger && std::fmod(v, 2) == 0) ||
        (p.kind == postfx::ParamKind::Number && v == p.min))
      usage_error("--" + flag + ": '" + f.text(flag, "") + "' is not " +
                  (p.kind == postfx::ParamKind::OddInteger ? "an odd whole number"
                   : whole                                 ? "a whole number"
                                                           : "above the minimum"));
    s.dof.params[p.name] = v;
  }
  if (const std::string err = postfx::validate(game::dof_settings(s.dof, {})); !err.empty())
    usage_error(err);
  s.aim.hip_fov_y_deg = static_cast<float>(f.number("fov", 60, 5, 150));
  s.aim.zoom = static_cast<float>(f.number("zoom", 2, 1, 10));
  s.aim.hip_f_number = static_cast<float>(f.number("f-number", 8, 0.5, 64));
  s.aim.aim_f_number = static_cast<float>(f.number("aim-f-number", 1.4, 0.5, 64));
  s.manual_focus_m = static_cast<float>(f.number("focus", 5, 0.3, 200));
  s.pull_time_s = static_cast<float>(f.number("pull-time", 0.35, 0.01, 10));
  s.bindings.pad.dead_zone = static_cast<float>(f.number("pad-dead-zone", 0.15, 0, 0.9));
  const double blades = f.number("aperture-blades", 0, 0, 16);
  if (blades != std::floor(blades) || blades == 1 || blades == 2)
    usage_error("--aperture-blades must be 0 (a circle) or 3..16");
  s.aperture.blades = static_cast<int>(blades);
  s.aperture.rotation_deg = static_cast<float>(f.number("aperture-rotation", 0, -360, 360));
  s.aperture.ratio = static_cast<float>(f.number("aperture-ratio", 1, 1, 4));
  if (!s.aperture.is_round() && !method->shapes_aperture) {
    postfx::DofSettings shaped = game::dof_settings(s.dof, {});
    shaped.coc.lens.aperture = s.aperture;
    usage_error(postfx::validate(shaped));
  }
  const std::string path = f.text("path", "cpu");
  if (path == "cpu")
    s.path = game::FramePathKind::Cpu;
  else if (path == "gl")
    s.path = game::FramePathKind::Gl;
  else
    usage_error("--path must be cpu or gl, not '" + path + "'");
  return s;
}

int run_headless(const Flags& f, const engine::Scene& scene, const game::GameSettings& settings,
                 const std::string& scene_name) {
  const std::string script_path =
      f.text("script", std::string(BOKEH_GAME_ASSETS) + "/walk_atrium.txt");
  const game::Script script = game::load_script(script_path);
  game::HeadlessOptions o;
  o.out_dir = f.text("out", "out/game");
  o.format = f.text("format", "png");
  if (o.format != "png" && o.format != "exr") usage_error("--format must be png or exr");
  o.frame_every = static_cast<int>(f.number("frame-every", 1, 0, 1e6));
  if (o.frame_every == 0) o.frame_every = 1 << 30;  // timings only (frame 0 still written)
  std::shared_ptr<void> gl_context;
  if (settings.path == game::FramePathKind::Gl) {
    std::string why;
    gl_context = gamewin::make_headless_gl_context(why);
    if (!gl_context) throw std::runtime_error("--path gl: no GL 4.5 context: " + why);
    o.make_gl_stage = [&scene] {
      std::string why_not;
      auto stage = gamewin::make_gl_stage(scene, why_not);
      if (!stage) throw std::runtime_error("--path gl: " + why_not);
      return stage;
    };
  }
  o.soak_s = f.number("soak", 0, 0, 1e6);
  const double max_growth_mib = f.number("soak-max-growth", 8, 0, 1e6);
  if (f.has("soak-max-growth") && o.soak_s == 0) usage_error("--soak-max-growth needs --soak");
  std::printf("dofgame: headless: %s, script %s, %dx%d, %s path, writing to %s/\n",
              scene_name.c_str(), script_path.c_str(), settings.width, settings.height,
              game::to_string(settings.path), o.out_dir.c_str());
  if (o.soak_s > 0)
    std::printf("dofgame: soak: the script again and again for %g s, resident memory checked\n",
                o.soak_s);
  std::fflush(stdout);  // before the progress bar on stderr
  const game::HeadlessSummary sum = game::play_headless(scene, script, settings, o);
  const double median = sum.frame_ms.quantile_ms(0.5);
  std::printf(
      "dofgame: %ld frames, frame path mean %.2f ms, median %.2f ms (%.1f fps), peak memory "
      "%.0f MiB; %s/timing.csv\n",
      sum.frames, sum.frame_ms.mean_ms(), median, 1000.0 / median, peak_rss_mib(),
      o.out_dir.c_str());
  if (o.soak_s <= 0) return 0;
  const double mib = 1024.0 * 1024.0;
  const double start = static_cast<double>(sum.rss_start_bytes) / mib;
  const double end = static_cast<double>(sum.rss_end_bytes) / mib;
  std::printf(
      "dofgame: soak: %d laps, %ld frames in %.1f s; resident memory %.1f MiB at %.1f s, %.1f MiB "
      "at the end (%+.2f MiB; bound %g MiB), at most %.1f MiB\n",
      sum.laps, sum.frames, sum.wall_s, start, sum.rss_start_at_s, end, end - start, max_growth_mib,
      static_cast<double>(sum.rss_max_bytes) / mib);
  if (sum.rss_end_bytes == 0) {
    std::fprintf(stderr, "dofgame: soak: cannot read /proc/self/statm\n");
    return 1;
  }
  if (end - start > max_growth_mib) {
    std::fprintf(stderr, "dofgame: soak failed: resident memory grew %.2f MiB (bound %g MiB)\n",
                 end - start, max_growth_mib);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Flags flags = parse_flags(argc, argv);
  if (flags.has("help")) {
    std::fputs(kUsage, stdout);
    std::fputs(method_help().c_str(), stdout);
    return 0;
  }
  if (flags.has("vsync") && flags.has("no-vsync")) usage_error("give --vsync or --no-vsync");
  const game::GameSettings settings = settings_from(flags);
  const std::string scene_name = flags.text("scene", "atrium");
  const std::string path = scene_file(scene_name);
  try {
    if (!std::filesystem::exists(path))
      throw std::runtime_error("cannot read scene '" + path + "': no such file");
    // Check the script before the (slow) scene load, so a typo fails at once.
    std::optional<game::Script> script;
    if (flags.has("script")) {
      script = game::load_script(flags.text("script", ""));
      game::GameSettings check = settings;
      game::apply_script_settings(*script, check);
    }
    engine::LoadOptions load_options;
    load_options.allow_outside_paths = flags.has("allow-outside-paths");
    const engine::Scene scene = engine::load_gltf(path, load_options);
    for (const std::string& w : scene.warnings)
      std::fprintf(stderr, "dofgame: warning: %s\n", w.c_str());
    // A soak is a headless run.
    if (flags.has("headless") || flags.has("soak"))
      return run_headless(flags, scene, settings, scene_name);

    gamewin::WindowOptions wo;
    wo.vsync = flags.has("vsync");
    wo.screenshot_path = flags.text("screenshot", "");
    std::string why;
    if (!gamewin::display_available(why)) {
      std::fprintf(stderr, "dofgame: no display (%s): running headless instead\n", why.c_str());
      return run_headless(flags, scene, settings, scene_name);
    }
    const int rc = gamewin::run_window(scene, settings, script ? &*script : nullptr, wo);
    std::printf("dofgame: peak memory %.0f MiB\n", peak_rss_mib());
    return rc;
  } catch (const game::ScriptError& e) {
    std::fprintf(stderr, "dofgame: error: %s\n", e.what());
    return 1;
  } catch (const engine::SceneError& e) {
    std::fprintf(stderr, "dofgame: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dofgame: error: %s\n", e.what());
    return 1;
  }
}

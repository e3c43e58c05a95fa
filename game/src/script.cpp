#include "game/script.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "game/player.h"

namespace game {
namespace {

class LineReader {
 public:
  LineReader(const std::string& name, int line, std::istringstream& words)
      : name_(name), line_(line), words_(words) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw ScriptError(name_ + ":" + std::to_string(line_) + ": " + what);
  }
  std::string word(const char* what) {
    std::string w;
    if (!(words_ >> w)) fail(std::string("missing ") + what);
    return w;
  }
  double number(const char* what) {
    const std::string w = word(what);
    try {
      std::size_t used = 0;
      const double v = std::stod(w, &used);
      if (used != w.size() || !std::isfinite(v)) throw std::invalid_argument(w);
      return v;
    } catch (const std::exception&) {
      fail(std::string(what) + " must be a number, not '" + w + "'");
    }
  }
  void expect(const char* keyword) {
    const std::string w = word(keyword);
    if (w != keyword) fail(std::string("expected '") + keyword + "', not '" + w + "'");
  }
  void end() {
    std::string extra;
    if (words_ >> extra) fail("unexpected '" + extra + "' at the end of the line");
  }

 private:
  const std::string& name_;
  int line_;
  std::istringstream& words_;
};

}  // namespace

Script parse_script(const std::string& text, const std::string& name) {
  Script s;
  s.name = name;
  bool have_duration = false;
  double last_time = 0;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    LineReader r(name, number, words);
    std::string command;
    if (!(words >> command)) continue;
    if (command == "fps") {
      s.fps = r.number("frames per second");
      if (!(s.fps >= 1 && s.fps <= 240)) r.fail("fps must be 1..240");
    } else if (command == "duration") {
      s.duration_s = r.number("seconds");
      if (!(s.duration_s > 0 && s.duration_s <= 3600)) r.fail("duration must be in (0, 3600] s");
      have_duration = true;
    } else if (command == "set") {
      const std::string key = r.word("setting name");
      s.settings.emplace_back(key, static_cast<float>(r.number("setting value")));
    } else if (command == "at") {
      const double t = r.number("time");
      if (!(t >= 0)) r.fail("time must be >= 0 s");
      last_time = std::max(last_time, t);
      const std::string what = r.word("command after the time");
      if (what == "pose") {
        ScriptPose p;
        p.t = t;
        for (int i = 0; i < 3; ++i) p.eye[i] = static_cast<float>(r.number("eye coordinate"));
        const std::string how = r.word("'yaw' or 'look'");
        if (how == "yaw") {
          p.yaw_deg = static_cast<float>(r.number("yaw (degrees)"));
          r.expect("pitch");
          p.pitch_deg = static_cast<float>(r.number("pitch (degrees)"));
        } else if (how == "look") {
          glm::vec3 target;
          for (int i = 0; i < 3; ++i)
            target[i] = static_cast<float>(r.number("look-at coordinate"));
          if (glm::length(target - p.eye) < 1e-4f) r.fail("look-at point equals the eye");
          const glm::vec2 yp = yaw_pitch_of(target - p.eye);
          p.yaw_deg = yp.x;
          p.pitch_deg = yp.y;
        } else {
          r.fail("pose wants 'yaw DEG pitch DEG' or 'look X Y Z', not '" + how + "'");
        }
        s.poses.push_back(p);
      } else if (what == "press" || what == "release") {
        const std::string key = r.word("key name");
        const auto k = key_from_name(key);
        if (!k) r.fail("unknown key '" + key + "' (" + key_names() + ")");
        s.events.push_back({t,
                            what == "press" ? ScriptEvent::Type::Press : ScriptEvent::Type::Release,
                            *k, glm::vec2(0.0f)});
      } else if (what == "mouse") {
        const float dx = static_cast<float>(r.number("mouse dx (pixels)"));
        const float dy = static_cast<float>(r.number("mouse dy (pixels)"));
        s.events.push_back({t, ScriptEvent::Type::Mouse, Key::W, glm::vec2(dx, dy)});
      } else if (what == "scroll") {
        const float n = static_cast<float>(r.number("scroll notches"));
        s.events.push_back({t, ScriptEvent::Type::Scroll, Key::W, glm::vec2(n, 0.0f)});
      } else if (what == "screenshot") {
        s.events.push_back({t, ScriptEvent::Type::Screenshot, Key::W, glm::vec2(0.0f)});
      } else if (what == "axis") {
        const std::string name = r.word("axis name");
        const auto a = axis_from_name(name);
        if (!a)
          r.fail("unknown axis '" + name +
                 "' (left_x, left_y, right_x, right_y, left_trigger or right_trigger)");
        const float v = static_cast<float>(r.number("axis value"));
        const bool trigger = *a == Axis::LeftTrigger || *a == Axis::RightTrigger;
        if (trigger ? !(v >= 0 && v <= 1) : !(v >= -1 && v <= 1))
          r.fail(name + (trigger ? " must be 0..1" : " must be -1..1"));
        s.events.push_back({t, ScriptEvent::Type::Axis, Key::W, glm::vec2(v, 0.0f), *a});
      } else {
        r.fail("unknown command '" + what +
               "' (pose, press, release, mouse, scroll, axis or screenshot)");
      }
    } else {
      r.fail("unknown command '" + command + "' (fps, duration, set or at)");
    }
    r.end();
  }
  if (s.poses.empty() && s.events.empty() && !have_duration)
    throw ScriptError(name + ": the script is empty (no poses, events or duration)");
  if (!have_duration) s.duration_s = last_time + 0.5;
  if (last_time > s.duration_s)
    throw ScriptError(name + ": an event at " + std::to_string(last_time) +
                      " s comes after the duration (" + std::to_string(s.duration_s) + " s)");
  auto by_time = [](const auto& a, const auto& b) { return a.t < b.t; };
  std::stable_sort(s.poses.begin(), s.poses.end(), by_time);
  std::stable_sort(s.events.begin(), s.events.end(), by_time);
  return s;
}

Script load_script(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScriptError(path + ": cannot read the script (no such file or no access)");
  std::stringstream text;
  text << in.rdbuf();
  return parse_script(text.str(), path);
}

bool script_pose_at(const Script& s, double t, ScriptPose& pose) {
  if (s.poses.empty() || t < s.poses.front().t || t > s.poses.back().t) return false;
  const auto next = std::upper_bound(s.poses.begin(), s.poses.end(), t,
                                     [](double v, const ScriptPose& p) { return v < p.t; });
  const ScriptPose& b = next == s.poses.end() ? s.poses.back() : *next;
  const ScriptPose& a = *(next - 1);
  const double span = b.t - a.t;
  const float u = span > 0 ? static_cast<float>((t - a.t) / span) : 1.0f;
  pose.t = t;
  pose.eye = a.eye + (b.eye - a.eye) * u;
  // Yaw the short way round.
  const float dyaw = std::remainder(b.yaw_deg - a.yaw_deg, 360.0f);
  pose.yaw_deg = a.yaw_deg + dyaw * u;
  pose.pitch_deg = a.pitch_deg + (b.pitch_deg - a.pitch_deg) * u;
  return true;
}

int ScriptPlayer::feed(double t1, InputState& input) {
  int screenshots = 0;
  const auto& ev = script_->events;
  while (next_ < ev.size() && ev[next_].t < t1) {
    const ScriptEvent& e = ev[next_++];
    switch (e.type) {
      case ScriptEvent::Type::Press: input.press(e.key); break;
      case ScriptEvent::Type::Release: input.release(e.key); break;
      case ScriptEvent::Type::Mouse: input.add_mouse(e.value); break;
      case ScriptEvent::Type::Scroll: input.add_scroll(e.value.x); break;
      case ScriptEvent::Type::Screenshot: ++screenshots; break;
      case ScriptEvent::Type::Axis: input.set_axis(e.axis, e.value.x); break;
    }
  }
  return screenshots;
}

}  // namespace game

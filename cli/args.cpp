#include "args.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace dofcli {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

const Flag* Args::find(const std::string& name) const {
  for (const Flag& f : flags_)
    if (f.name == name) return &f;
  return nullptr;
}

const Flag& Args::declared(const std::string& name) const {
  const Flag* f = find(name);
  if (!f) throw std::logic_error("flag --" + name + " is not declared");
  return *f;
}

void Args::parse(std::span<const std::string> argv) {
  // Help wins over any mistake elsewhere on the line.
  for (const std::string& arg : argv)
    if (arg == "--help" || arg == "-h") {
      help_ = true;
      return;
    }
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& arg = argv[i];
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0)
      throw UsageError("unexpected argument '" + arg + "' (flags start with --)");
    const std::size_t eq = arg.find('=');
    const std::string name = arg.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
    const Flag* f = find(name);
    if (!f) throw UsageError("unknown flag --" + name);
    std::string value;
    if (f->value.empty()) {
      if (eq != std::string::npos) throw UsageError("--" + name + " takes no value");
    } else if (eq != std::string::npos) {
      value = arg.substr(eq + 1);
      if (value.empty()) throw UsageError("--" + name + " needs a value (" + f->value + ")");
    } else {
      // A following "--word" is the next flag, not this one's value; negative numbers pass.
      const bool next_is_flag =
          i + 1 < argv.size() && argv[i + 1].size() > 2 && argv[i + 1].compare(0, 2, "--") == 0;
      if (i + 1 >= argv.size() || next_is_flag || argv[i + 1].empty())
        throw UsageError("--" + name + " needs a value (" + f->value + ")");
      value = argv[++i];
    }
    given_.emplace_back(name, value);
  }
}

bool Args::has(const std::string& name) const {
  declared(name);
  for (const auto& [n, v] : given_)
    if (n == name) return true;
  return false;
}

std::string Args::text(const std::string& name) const {
  const Flag& f = declared(name);
  // The last occurrence wins, as in most tools.
  for (auto it = given_.rbegin(); it != given_.rend(); ++it)
    if (it->first == name) return it->second;
  return f.fallback;
}

std::string Args::required(const std::string& name) const {
  const Flag& f = declared(name);
  if (!has(name)) throw UsageError("missing --" + name + " " + f.value);
  return text(name);
}

float Args::number(const std::string& name) const {
  const std::string s = text(name);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v) ||
      std::abs(v) > std::numeric_limits<float>::max())
    throw UsageError("--" + name + ": '" + s + "' is not a finite number");
  return static_cast<float>(v);
}

int Args::integer(const std::string& name) const {
  const std::string s = text(name);
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE ||
      v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw UsageError("--" + name + ": '" + s + "' is not an integer");
  return static_cast<int>(v);
}

namespace {

// "  --flag VALUE   help text", the text word-wrapped to kWidth columns under itself.
void write_entry(std::ostringstream& o, const std::string& flag, const std::string& text) {
  constexpr std::size_t kIndent = 26, kWidth = 100;
  std::string line = "  " + flag;
  if (line.size() + 2 > kIndent) {
    o << line << "\n";
    line.clear();
  }
  line.resize(kIndent, ' ');
  std::istringstream words(text);
  bool first = true;
  for (std::string word; words >> word; first = false) {
    if (!first && line.size() + 1 + word.size() > kWidth) {
      o << line << "\n";
      line.assign(kIndent, ' ');
      first = true;
    }
    if (!first) line += ' ';
    for (char& c : word)
      if (c == '\x1f') c = ' ';
    line += word;
  }
  o << line << "\n";
}

}  // namespace

std::string Args::help(const std::string& usage, const std::string& description) const {
  std::ostringstream o;
  o << "usage: " << usage << "\n\n" << description << "\n";
  std::string group = "\x01";
  for (const Flag& f : flags_) {
    if (f.group != group) {
      group = f.group;
      o << "\n" << (group.empty() ? std::string("Flags") : group) << ":\n";
    }
    std::string text = f.help;
    if (!f.fallback.empty()) text += " [default:\x1f" + f.fallback + "]";  // kept on one line
    write_entry(o, "--" + f.name + (f.value.empty() ? "" : " " + f.value), text);
  }
  write_entry(o, "--help, -h", "this help");
  return o.str();
}

}  // namespace dofcli

// The registry: one line per method. Adding a method is its folder under postfx/methods/ and
// one line here (and one in postfx/gl/src/gl_methods.cpp for its GL passes).
#include <sstream>
#include <stdexcept>

#include "method.h"

namespace postfx {

const MethodModule& poisson_module();
const MethodModule& gaussian_module();
const MethodModule& circular_module();
const MethodModule& layered_module();

const std::vector<const MethodModule*>& method_modules() {
  static const std::vector<const MethodModule*> all = {
      &poisson_module(),
      &gaussian_module(),
      &circular_module(),
      &layered_module(),
  };
  return all;
}

const std::vector<const MethodInfo*>& methods() {
  static const std::vector<const MethodInfo*> all = [] {
    std::vector<const MethodInfo*> v;
    for (const MethodModule* m : method_modules()) v.push_back(&m->info);
    return v;
  }();
  return all;
}

const MethodInfo& default_method() {
  return *find_method("layered");
}

const MethodModule& method_module(std::string_view name) {
  for (const MethodModule* m : method_modules())
    if (m->info.name == name) return *m;
  throw std::invalid_argument("unknown method '" + std::string(name) + "' (use " + method_names() +
                              ")");
}

const MethodInfo* find_method(std::string_view name) {
  for (const MethodModule* m : method_modules())
    if (m->info.name == name) return &m->info;
  return nullptr;
}

std::string method_names() {
  std::string out;
  const auto& all = methods();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) out += i + 1 == all.size() ? " or " : ", ";
    out += all[i]->name;
  }
  return out;
}

const MethodInfo& next_method(std::string_view name) {
  const auto& all = methods();
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i]->name == name) return *all[(i + 1) % all.size()];
  return *all.front();
}

const ParamSpec* find_param(const MethodInfo& m, std::string_view name) {
  for (const ParamSpec& p : m.params)
    if (p.name == name) return &p;
  return nullptr;
}

const Preset* find_preset(const MethodInfo& m, std::string_view name) {
  for (const Preset& p : m.presets)
    if (p.name == name) return &p;
  return nullptr;
}

const Preset* find_tier(const MethodInfo& m, std::string_view tier) {
  for (const Preset& p : m.presets)
    if (p.tier == tier) return &p;
  return nullptr;
}

double param_value(const MethodInfo& m, const MethodParams& params, std::string_view name) {
  const ParamSpec* spec = find_param(m, name);
  if (!spec) throw std::invalid_argument(m.name + " has no parameter '" + std::string(name) + "'");
  const auto it = params.find(name);
  return it == params.end() ? spec->default_value : it->second;
}

std::string describe(const MethodInfo& m, const MethodParams& params) {
  std::ostringstream out;
  out << m.name << " (";
  for (std::size_t i = 0; i < m.params.size(); ++i) {
    const ParamSpec& p = m.params[i];
    const double v = param_value(m, params, p.name);
    out << (i ? ", " : "") << p.name << " ";
    if (p.kind == ParamKind::Switch)
      out << (v != 0 ? "on" : "off");
    else
      out << v;
  }
  out << ")";
  return out.str();
}

}  // namespace postfx

// The registry of depth-of-field methods: what every front end (dof apply, dof eval, the
// benchmarks, the game) iterates instead of naming a method. Each method lives in its own
// folder, postfx/methods/<name>/, and appears here through one line of src/registry.cpp.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "base/export.h"

namespace postfx {

// A method's quality parameters, by name; a missing entry takes the parameter's default.
using MethodParams = std::map<std::string, double, std::less<>>;

enum class ParamKind {
  Integer,     // whole number in [min, max]
  OddInteger,  // odd whole number in [min, max]
  Number,      // real number in (min, max]
  Switch,      // 0 or 1; front ends offer --no-NAME when the default is 1
};

struct ParamSpec {
  std::string name;  // also the command-line flag: --NAME
  ParamKind kind;
  double min, max, default_value;
  std::string help;  // one line, with its unit
};

// A named assignment of some of a method's parameters. `tier` is "low", "medium" or "high" for
// the three presets the game's quality setting picks, empty for the others; dof eval runs all.
struct Preset {
  std::string name;
  std::string tier;
  MethodParams values;
};

struct MethodInfo {
  std::string name;     // as typed: --method NAME
  std::string summary;  // one line for --help
  std::vector<ParamSpec> params;
  std::vector<Preset> presets;
  // Draws its discs in the lens's aperture shape (base::Aperture: blades, rotation, ratio);
  // the others draw round discs only, and validate() refuses a shaped aperture for them.
  bool shapes_aperture = false;
};

// Every method, in a fixed order (the order of --help, the eval report and the M key).
BOKEH_API const std::vector<const MethodInfo*>& methods();
// nullptr when no method has this name.
BOKEH_API const MethodInfo* find_method(std::string_view name);
// "poisson, gaussian or circular": for messages.
BOKEH_API std::string method_names();
// The method a front end starts with: the most realistic (dof apply, dof truth's comparisons,
// the game).
BOKEH_API const MethodInfo& default_method();
// The next method after `name` in registry order, wrapping (the game's M key).
BOKEH_API const MethodInfo& next_method(std::string_view name);

BOKEH_API const ParamSpec* find_param(const MethodInfo& m, std::string_view name);
BOKEH_API const Preset* find_preset(const MethodInfo& m, std::string_view name);
// The preset of this tier ("low", "medium", "high"); nullptr when the method has none.
BOKEH_API const Preset* find_tier(const MethodInfo& m, std::string_view tier);
// A parameter's value in `params`, or its default when absent. Throws std::invalid_argument
// when the method has no such parameter.
BOKEH_API double param_value(const MethodInfo& m, const MethodParams& params,
                             std::string_view name);
// "circular (components 2, radius 8)": every parameter with its value.
BOKEH_API std::string describe(const MethodInfo& m, const MethodParams& params);

}  // namespace postfx

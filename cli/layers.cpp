#include "layers.h"

#include <algorithm>
#include <cctype>

#include "args.h"

namespace dofcli {
namespace {

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

bool same_ignoring_case(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

// "ViewLayer.Combined.R" -> {"ViewLayer.Combined", "R"}; "R" -> {"", "R"}. Split at the last
// dot, as Blender parses its own names (a view layer's name may hold dots).
std::pair<std::string, std::string> split_last(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos) return {"", name};
  return {name.substr(0, dot), name.substr(dot + 1)};
}

std::string join_name(const std::string& prefix, const std::string& last) {
  return prefix.empty() ? last : prefix + "." + last;
}

// The view layer of a layer prefix: "ViewLayer.Combined" -> "ViewLayer"; "rgba" -> "rgba".
std::string view_layer_of(const std::string& prefix) {
  const auto [layer, pass] = split_last(prefix);
  return layer.empty() ? pass : layer;
}

bool is_combined(const std::string& prefix) {
  return !split_last(prefix).first.empty() && split_last(prefix).second == "Combined";
}

int find(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

// Every prefix P (possibly "") whose P.R, P.G and P.B are all channels, in file order.
std::vector<ColorChannels> color_layers(const std::vector<std::string>& names) {
  std::vector<ColorChannels> out;
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    // Named, not bound: clang 14 (the fuzz build) lets no lambda capture a structured binding.
    const auto split = split_last(names[i]);
    const std::string& prefix = split.first;
    if (split.second != "R") continue;
    const int g = find(names, join_name(prefix, "G")), b = find(names, join_name(prefix, "B"));
    const bool seen = std::any_of(out.begin(), out.end(),
                                  [&](const ColorChannels& c) { return c.prefix == prefix; });
    if (g >= 0 && b >= 0 && !seen) out.push_back({{i, g, b}, prefix, false});
  }
  return out;
}

std::vector<std::string> prefixes(const std::vector<ColorChannels>& layers) {
  std::vector<std::string> out;
  for (const ColorChannels& c : layers)
    out.push_back(c.prefix.empty() ? "(plain R, G, B)" : c.prefix);
  return out;
}

// Channels that name a depth by the conventions the header lists, with their layers.
std::vector<DepthChannel> depth_candidates(const std::vector<std::string>& names) {
  const std::vector<ColorChannels> colors = color_layers(names);
  std::vector<DepthChannel> out;
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    if (same_ignoring_case(names[i], "depth")) {
      out.push_back({i, ""});
      continue;
    }
    const auto split = split_last(names[i]);
    const std::string& prefix = split.first;
    if (split.second != "Z" || prefix.empty()) continue;
    const auto [layer, pass] = split_last(prefix);
    if (same_ignoring_case(pass, "depth")) {
      out.push_back({i, layer});  // ViewLayer.Depth.Z, depth.Z
    } else if (std::any_of(colors.begin(), colors.end(),
                           [&](const ColorChannels& c) { return c.prefix == prefix; })) {
      out.push_back({i, view_layer_of(prefix)});  // a colour layer's own Z: rgba.Z
    }
  }
  return out;
}

std::vector<std::string> names_of(const std::vector<DepthChannel>& depths,
                                  const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const DepthChannel& d : depths) out.push_back(names[d.index]);
  return out;
}

// The colour layer of view layer `layer`: its Combined pass, else its only colour layer;
// nullptr when it has none, RuntimeError when it has several and no Combined.
const ColorChannels* in_view_layer(const std::vector<ColorChannels>& layers,
                                   const std::string& layer, const std::string& file) {
  std::vector<const ColorChannels*> match;
  for (const ColorChannels& c : layers)
    if (!c.prefix.empty() && view_layer_of(c.prefix) == layer) match.push_back(&c);
  for (const ColorChannels* c : match)
    if (c->prefix == layer + ".Combined") return c;
  if (match.size() > 1) {
    std::vector<std::string> found;
    for (const ColorChannels* c : match) found.push_back(c->prefix);
    throw RuntimeError("colour file " + quoted(file) + " has several colour layers in " +
                       quoted(layer) + " and no " + quoted(layer + ".Combined") + " (" +
                       joined(found) + "); pick one with --color FILE:LAYER");
  }
  return match.empty() ? nullptr : match.front();
}

}  // namespace

DepthChannel pick_depth_channel(const std::vector<std::string>& names, const std::string& channel,
                                const std::string& view_layer, const std::string& file) {
  const std::vector<DepthChannel> candidates = depth_candidates(names);
  if (!channel.empty()) {
    const int i = find(names, channel);
    if (i < 0)
      throw RuntimeError("depth file " + quoted(file) + " has no channel " + quoted(channel) +
                         " (it has: " + joined(names) + ")");
    for (const DepthChannel& d : candidates)
      if (d.index == i) return d;
    return {i, ""};
  }
  const bool layered = std::any_of(candidates.begin(), candidates.end(),
                                   [](const DepthChannel& d) { return !d.layer.empty(); });
  if (!view_layer.empty() && layered) {
    std::vector<DepthChannel> in_layer;
    for (const DepthChannel& d : candidates)
      if (d.layer == view_layer) in_layer.push_back(d);
    if (in_layer.size() == 1) return in_layer.front();
    if (in_layer.empty())
      throw RuntimeError("depth file " + quoted(file) + " has no depth in layer " +
                         quoted(view_layer) +
                         " (its depth channels: " + joined(names_of(candidates, names)) + ")");
    throw RuntimeError("depth file " + quoted(file) + " has several depth channels in layer " +
                       quoted(view_layer) + " (" + joined(names_of(in_layer, names)) +
                       "); name one: --depth FILE:CHANNEL");
  }
  if (const int z = find(names, "Z"); z >= 0) return {z, ""};
  if (candidates.size() == 1) return candidates.front();
  if (candidates.size() > 1)
    throw RuntimeError("depth file " + quoted(file) + " has several depth channels (" +
                       joined(names_of(candidates, names)) +
                       "); pick one with --layer NAME (the part before .Depth.Z) or "
                       "--depth FILE:CHANNEL");
  if (names.size() == 1) return {0, ""};
  throw RuntimeError("cannot tell which channel of depth file " + quoted(file) +
                     " is the depth (it has: " + joined(names) +
                     "); name it: --depth FILE:CHANNEL");
}

ColorChannels pick_color_channels(const std::vector<std::string>& names, const std::string& prefix,
                                  const std::string& view_layer, const std::string& depth_layer,
                                  const std::string& file) {
  const std::vector<ColorChannels> layers = color_layers(names);
  const auto listing = [&] {
    return " (layers with R, G and B: " + (layers.empty() ? "none" : joined(prefixes(layers))) +
           "; channels: " + joined(names) + ")";
  };
  if (!prefix.empty()) {
    for (const ColorChannels& c : layers)
      if (c.prefix == prefix) return c;
    throw RuntimeError("colour file " + quoted(file) + " has no layer " + quoted(prefix) +
                       " with R, G and B" + listing());
  }
  const bool layered = std::any_of(layers.begin(), layers.end(),
                                   [](const ColorChannels& c) { return !c.prefix.empty(); });
  if (!view_layer.empty() && layered) {
    if (const ColorChannels* c = in_view_layer(layers, view_layer, file)) return *c;
    throw RuntimeError("colour file " + quoted(file) + " has no colour in layer " +
                       quoted(view_layer) + listing());
  }
  if (!depth_layer.empty())
    if (const ColorChannels* c = in_view_layer(layers, depth_layer, file)) return *c;
  for (const ColorChannels& c : layers)
    if (c.prefix.empty()) return c;
  if (layers.size() == 1) return layers.front();
  std::vector<const ColorChannels*> combined;
  for (const ColorChannels& c : layers)
    if (is_combined(c.prefix)) combined.push_back(&c);
  if (combined.size() == 1) return *combined.front();
  if (layers.size() > 1)
    throw RuntimeError("colour file " + quoted(file) + " has several colour layers (" +
                       joined(prefixes(layers)) +
                       "); pick one with --layer NAME (the part before .Combined) or "
                       "--color FILE:LAYER");
  const bool dotted = std::any_of(names.begin(), names.end(), [](const std::string& n) {
    return n.find('.') != std::string::npos;
  });
  if (dotted || names.empty())
    throw RuntimeError("cannot tell which channels of colour file " + quoted(file) +
                       " are R, G and B (it has: " + joined(names) +
                       "); name the layer: --color FILE:LAYER");
  if (names.size() < 3) return {{0, 0, 0}, "", true};
  return {{0, 1, 2}, "", false};
}

}  // namespace dofcli

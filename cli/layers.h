// Which channels of an image file are the colour and which the depth: plain R, G, B and Z,
// or the layers of a multilayer EXR, named as Blender names them, <view layer>.<pass>.<channel>
// ("ViewLayer.Combined.R", "ViewLayer.Depth.Z"). Pure functions on the channel names; a
// channel that cannot be identified, or one of several that fit, is a RuntimeError that lists
// what the file has and the flag that picks.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace dofcli {

struct ColorChannels {
  std::array<int, 3> rgb{};  // indices into the names
  std::string prefix;        // the layer they share: "" for plain R, G, B, or "ViewLayer.Combined"
  bool grey = false;         // one (or two: grey + alpha) unlayered channels: R = G = B
};

struct DepthChannel {
  int index = 0;
  std::string layer;  // the layer it belongs to: "ViewLayer" for ViewLayer.Depth.Z; "" for Z
};

// `file` names the file in messages. `view_layer` (--layer) restricts the choice to one layer;
// "" lets the names decide.
//
// Depth: `channel` given (--depth FILE:CHANNEL): that one. Else a channel named Z; else the
// one depth pass, <layer>.Depth.Z (or .depth.Z, "depth.Z" without a layer), <layer>.Z of a
// colour layer, or a channel named depth; else, in a file of a single channel, that channel.
DepthChannel pick_depth_channel(const std::vector<std::string>& names, const std::string& channel,
                                const std::string& view_layer, const std::string& file);

// Colour: `prefix` given (--color FILE:LAYER): its .R, .G, .B. Else, among the layers with R, G
// and B: that of --layer, or of the depth's layer (`depth_layer`, its Combined pass), else plain
// R, G, B, else the only one, else the only Combined pass. A file without layered names and
// without R, G, B keeps the old rule: its first three channels, or one as grey.
ColorChannels pick_color_channels(const std::vector<std::string>& names, const std::string& prefix,
                                  const std::string& view_layer, const std::string& depth_layer,
                                  const std::string& file);

}  // namespace dofcli

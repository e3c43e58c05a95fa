// The evaluation's speed-against-accuracy charts: each preset a dot at (time, score), the
// Pareto front (no other preset both faster and better) drawn as a line; as SVG and as PNG.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace eval {

struct ChartPoint {
  std::string label;
  double ms = 0;          // x, drawn on a log scale
  double value = 0;       // y, higher is better
  std::size_t group = 0;  // the dot's colour: the method's index in postfx::methods()
};

struct ChartSpec {
  std::string y_label;  // e.g. "PSNR, tone-mapped sRGB, dB (mean over scenes)"
  double y_step = 1.0;  // spacing of the y grid
};

// Fastest first; each point is better than every faster one.
std::vector<ChartPoint> pareto_front(std::vector<ChartPoint> points);

std::string chart_svg(const std::vector<ChartPoint>& points, const ChartSpec& spec);
// Through OpenImageIO (text with its FreeType support and the DejaVu fonts). Returns an empty
// string on success, else why not.
std::string write_chart_png(const std::string& path, const std::vector<ChartPoint>& points,
                            const ChartSpec& spec);

}  // namespace eval

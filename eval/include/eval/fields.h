// One row of dof eval's results (a preset on a scene) and the one table of its fields, from
// which the CSV columns, the JSON keys and the report's accuracy columns are all written, so a
// new field is one line of the table.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "postfx/dof.h"

namespace eval {

// How much of a shot each failure-mode score rests on (the same for every preset of a shot).
struct RegionCounts {
  std::size_t halo_pixels = 0, near_pixels = 0, highlights = 0;
  // Flicker: the pixels (a mean over the frame pairs) where the truth itself changes by more
  // than 2/255, i.e. where the motion shows; 0 when the shot has no flicker frames.
  std::size_t moving_pixels = 0;
};

struct Row {
  std::string shot, scene, preset, method;  // shot: eval/shots.h; scene: its NAME.glb
  std::size_t method_index = 0;             // in postfx::methods()
  postfx::PassTimes passes;  // the median of each of the method's passes, in its order
  double ms = 0;             // the median total
  std::size_t working_bytes = 0;
  double psnr_linear = NAN, psnr_srgb = NAN, ssim = NAN, halo_psnr = NAN, near_psnr = NAN;
  double halo_psnr_linear = NAN, halo_ssim = NAN, near_psnr_linear = NAN, near_ssim = NAN;
  double bokeh_iou = NAN, bokeh_asymmetry = NAN, bokeh_ripple = NAN, bokeh_edge = NAN;
  // The highlights against the truth's (match_highlight): energy ratio and shape IoU.
  double highlight_energy = NAN, highlight_iou = NAN;
  double flicker = NAN;
  double psnr_srgb_2k = NAN;  // against the truth with twice the samples (--convergence)
  RegionCounts counts;
};

// A field's value in one row: absent (a pass the row's method does not have: an empty CSV cell,
// no JSON key), text, a count, or a number (NaN when not measured: empty cell, JSON null).
using Value = std::variant<std::monostate, std::string, std::size_t, double>;

struct Field {
  std::string csv;    // CSV column
  std::string group;  // the JSON object holding the key; empty: the row's top level
  std::string key;    // JSON key
  std::function<Value(const Row&)> get;
  // Heading in the report's accuracy table (for a pass, in table B.1); empty: not there.
  std::string report = {};
  int decimals = 2;  // there
};

// The JSON group of the per-pass times ("passes_ms": {"coc": ..., ...}).
inline constexpr const char* kPassesGroup = "passes_ms";

// Every field, in CSV order: scene, preset, method, the total time, one per pass name that any
// row has (in the order first met), working memory, then the scores.
std::vector<Field> fields(const std::vector<Row>& rows);

// "1.2346" (4 decimals by default); "" for NaN.
std::string format_number(double v, int decimals = 4);
// The field's value as a number (NaN when absent or text), for means over scenes.
double number_of(const Value& v);

void write_csv(std::ostream& out, const std::vector<Field>& fields, const std::vector<Row>& rows);
// {HEADER KEYS..., "rows": [{...}, ...]}: the header holds the run's settings.
void write_json(std::ostream& out, const std::vector<std::pair<std::string, Value>>& header,
                const std::vector<Field>& fields, const std::vector<Row>& rows);

}  // namespace eval

// dof eval's report.md: the summary, the shots and what each band rests on in each, the best
// preset per time budget, the accuracy and failure-mode table (means over the shots) and one
// table per score with each shot's numbers, the seed's tables B.1 (per pass), B.2 (total) and B.3
// (memory), the doubling-K check and the gallery's crops.
#pragma once

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "eval/fields.h"
#include "eval/shots.h"

namespace eval {

// A failure-mode score rests on at least this much of a shot, or it is not measured: the
// bands (and flicker's moving pixels) 0.25 % of the frame, bokeh shape 3 isolated highlights.
struct MinimumCounts {
  std::size_t band_pixels = 0, highlights = 3;
};
MinimumCounts minimum_counts(int width, int height);

struct ShotSummary {
  std::string name, scene, what;
  Motion motion = Motion::None;
  std::vector<std::pair<std::string, std::string>> crops;  // what, file
  RegionCounts counts;
  // --convergence: the truth with K lens samples against the one with 2K (sRGB PSNR), over
  // the whole frame and in the halo and near-edge bands (NaN where a band has no pixel).
  double truth_k_vs_2k_psnr = NAN, truth_k_vs_2k_halo_psnr = NAN, truth_k_vs_2k_near_psnr = NAN;
  double max_convergence_delta = NAN;
};

struct ReportInputs {
  const std::vector<Row>& rows;
  const std::vector<Field>& fields;
  const std::vector<ShotSummary>& shots;
  std::string header;
  MinimumCounts minimum;
  std::vector<std::string> bests;
  std::vector<std::string> crop_presets;
  bool gallery = true, convergence = false;
};

void write_report(const std::filesystem::path& dir, const ReportInputs& in);

}  // namespace eval

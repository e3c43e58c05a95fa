// dof eval's report.md: the summary, the best preset per time budget, the accuracy and
// failure-mode table, the seed's tables B.1 (per pass), B.2 (total) and B.3 (memory), the
// doubling-K check and the gallery's crops.
#pragma once

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "eval/fields.h"

namespace eval {

struct SceneSummary {
  std::string name;
  std::vector<std::pair<std::string, std::string>> crops;  // what, file
  std::size_t highlights = 0, halo_pixels = 0, near_pixels = 0;
  double truth_k_vs_2k_psnr = NAN, max_convergence_delta = NAN;
};

struct ReportInputs {
  const std::vector<Row>& rows;
  const std::vector<Field>& fields;
  const std::vector<SceneSummary>& scenes;
  std::string header;
  std::vector<std::string> bests;
  std::vector<std::string> crop_presets;
  bool gallery = true, convergence = false;
};

void write_report(const std::filesystem::path& dir, const ReportInputs& in);

}  // namespace eval

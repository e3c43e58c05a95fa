#include "report.h"

#include <algorithm>
#include <fstream>

namespace eval {

void write_report(const std::filesystem::path& dir, const ReportInputs& in) {
  const std::vector<Row>& rows = in.rows;
  std::ofstream md(dir / "report.md");
  md << "# dof eval report\n\n" << in.header << "\n\n";
  md << "![time against PSNR](chart_psnr.png)\n\n![time against SSIM](chart_ssim.png)\n\n";
  for (const std::string& b : in.bests) md << "- " << b << "\n";
  // Means over the scenes, per preset, in preset order.
  std::vector<std::string> order;
  for (const Row& r : rows)
    if (std::find(order.begin(), order.end(), r.preset) == order.end()) order.push_back(r.preset);
  const auto mean_of = [&](const std::string& preset, const Field& field) {
    double s = 0;
    int n = 0;
    for (const Row& r : rows)
      if (r.preset == preset) {
        const double v = number_of(field.get(r));
        if (std::isnan(v)) continue;
        s += v;
        ++n;
      }
    return n ? s / n : NAN;
  };
  const auto field_named = [&](const std::string& csv) -> const Field& {
    return *std::find_if(in.fields.begin(), in.fields.end(),
                         [&](const Field& f) { return f.csv == csv; });
  };
  const auto table_head = [&](const std::vector<std::string>& headings) {
    md << "| preset |";
    for (const std::string& h : headings) md << " " << h << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < headings.size(); ++i) md << "---|";
    md << "\n";
  };
  // The accuracy table's columns are the fields that name a report heading; B.1's the passes.
  std::vector<const Field*> accuracy, passes;
  for (const Field& f : in.fields) {
    if (f.group == kPassesGroup)
      passes.push_back(&f);
    else if (!f.report.empty())
      accuracy.push_back(&f);
  }
  md << "\n## Accuracy and failure modes (mean over scenes)\n\n";
  {
    std::vector<std::string> headings;
    for (const Field* f : accuracy) headings.push_back(f->report);
    table_head(headings);
  }
  for (const std::string& p : order) {
    md << "| " << p << " |";
    for (const Field* f : accuracy) md << " " << format_number(mean_of(p, *f), f->decimals) << " |";
    md << "\n";
  }
  md << "\nHalo band: background next to in-focus silhouettes. Near-edge band: in-focus pixels "
        "that blurry foreground should cover. Bokeh: isolated highlights against the ideal disc "
        "(IoU 1, asymmetry 0, ripple 0 are ideal; edge error against the truth's radial "
        "profile). Flicker: frame-to-frame change minus the truth's, camera panning a quarter "
        "pixel a frame over anti-aliased input. eval.csv and eval.json also hold each band's "
        "linear PSNR and SSIM.\n";
  // One column per pass any method has; empty where a preset's method has no such pass.
  md << "\n## B.1: time per pass, ms (mean over scenes)\n\n";
  {
    std::vector<std::string> headings;
    for (const Field* f : passes) headings.push_back(f->report);
    table_head(headings);
  }
  for (const std::string& p : order) {
    md << "| " << p << " |";
    for (const Field* f : passes) md << " " << format_number(mean_of(p, *f), f->decimals) << " |";
    md << "\n";
  }
  const Field& ms = field_named("ms");
  md << "\n## B.2: total time per method, ms\n\n";
  {
    std::vector<std::string> headings;
    for (const SceneSummary& s : in.scenes) headings.push_back(s.name);
    headings.push_back("mean");
    table_head(headings);
  }
  for (const std::string& p : order) {
    md << "| " << p << " |";
    for (const SceneSummary& s : in.scenes)
      for (const Row& r : rows)
        if (r.preset == p && r.scene == s.name) md << " " << format_number(r.ms, 2) << " |";
    md << " " << format_number(mean_of(p, ms), 2) << " |\n";
  }
  const Field& bytes = field_named("working_bytes");
  md << "\n## B.3: memory per method\n\nThe buffers each method allocates (full-res CoC, "
        "quarter-res colour and CoC, the blur's intermediates), from "
        "`DepthOfField::working_bytes()`.\n\n| preset | MiB |\n|---|---|\n";
  for (const std::string& p : order)
    md << "| " << p << " | " << format_number(mean_of(p, bytes) / (1024.0 * 1024.0), 2) << " |\n";
  if (in.convergence) {
    md << "\n## Convergence of the ground truth\n\nEach preset scored against the truth with K "
          "and with 2K lens samples; the largest change of its sRGB PSNR.\n\n"
          "| scene | truth K vs 2K, PSNR sRGB dB | largest change of a preset's PSNR, dB |\n"
          "|---|---|---|\n";
    for (const SceneSummary& s : in.scenes)
      md << "| " << s.name << " | " << format_number(s.truth_k_vs_2k_psnr, 2) << " | "
         << format_number(s.max_convergence_delta, 3) << " |\n";
  }
  if (in.gallery) {
    md << "\n## Gallery\n\nEach scene's ground truth, sharp frame, every preset and its error "
          "heat map (|error| of the tone-mapped image, 0 black, 0.25 and above white) are in "
          "`gallery/SCENE/`. Crops, left to right: truth, then";
    for (const std::string& p : in.crop_presets) md << " " << p;
    md << " (each method's medium preset, and each preset that sets a switch away from its "
          "default).\n";
    for (const SceneSummary& s : in.scenes) {
      md << "\n### " << s.name << "\n\n![truth](gallery/" << s.name << "/truth.png)\n";
      for (const auto& [what, file] : s.crops)
        md << "\n" << what << ":\n\n![" << what << "](" << file << ")\n";
    }
  }
}

}  // namespace eval

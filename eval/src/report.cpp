#include "report.h"

#include <algorithm>
#include <fstream>

namespace eval {

MinimumCounts minimum_counts(int width, int height) {
  const auto pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  return {std::max<std::size_t>(16, pixels / 400), 3};
}

namespace {

const char* motion_name(Motion m) {
  return m == Motion::Pan ? "pan" : m == Motion::Path ? "path" : "";
}

}  // namespace

void write_report(const std::filesystem::path& dir, const ReportInputs& in) {
  const std::vector<Row>& rows = in.rows;
  const MinimumCounts& min = in.minimum;
  std::ofstream md(dir / "report.md");
  md << "# dof eval report\n\n" << in.header << "\n\n";
  // What each failure-mode score rests on, shot by shot, so a mean is read with its support.
  md << "## Shots\n\nA failure-mode score is measured on a shot only where its region reaches "
        "the minimum: "
     << min.band_pixels << " pixels for the halo and near-edge bands (0.25 % of the frame), "
     << min.highlights << " isolated highlights for bokeh shape, " << min.band_pixels
     << " moving pixels (the truth changing by over 2/255 a frame) for flicker.\n\n"
     << "| shot | scene | halo-band px | near-edge px | highlights | flicker: moving px "
        "(motion) | what it tests |\n|---|---|---|---|---|---|---|\n";
  for (const ShotSummary& s : in.shots) {
    md << "| " << s.name << " | " << s.scene << " | " << s.counts.halo_pixels << " | "
       << s.counts.near_pixels << " | " << s.counts.highlights << " | ";
    if (s.motion != Motion::None)
      md << s.counts.moving_pixels << " (" << motion_name(s.motion) << ")";
    md << " | " << s.what << " |\n";
  }
  struct Support {
    const char* score;
    std::size_t minimum;
    const char* unit;
    std::size_t (*count)(const RegionCounts&);
  };
  const Support supports[] = {
      {"halo band", min.band_pixels, "px", [](const RegionCounts& c) { return c.halo_pixels; }},
      {"near-edge band", min.band_pixels, "px",
       [](const RegionCounts& c) { return c.near_pixels; }},
      {"bokeh shape", min.highlights, "highlights",
       [](const RegionCounts& c) { return c.highlights; }},
      {"flicker", min.band_pixels, "moving px",
       [](const RegionCounts& c) { return c.moving_pixels; }},
  };
  md << "\n";
  for (const Support& sup : supports) {
    std::vector<std::string> on;
    std::vector<std::string> scenes;
    for (const ShotSummary& s : in.shots)
      if (sup.count(s.counts) >= sup.minimum) {
        on.push_back(s.name + " (" + std::to_string(sup.count(s.counts)) + ")");
        if (std::find(scenes.begin(), scenes.end(), s.scene) == scenes.end())
          scenes.push_back(s.scene);
      }
    md << "- **" << sup.score << "**: " << on.size() << " shots in " << scenes.size()
       << " scenes reach the minimum of " << sup.minimum << " " << sup.unit;
    if (on.size() < 3) md << " (FEWER THAN THREE)";
    md << ":";
    for (std::size_t i = 0; i < on.size(); ++i) md << (i ? ", " : " ") << on[i];
    md << "\n";
  }
  md << "\n";
  md << "![time against PSNR](chart_psnr.png)\n\n![time against SSIM](chart_ssim.png)\n\n";
  for (const std::string& b : in.bests) md << "- " << b << "\n";
  // Means over the shots, per preset, in preset order.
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
  md << "\n## Accuracy and failure modes (mean over the shots where each is measured)\n\n";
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
        "pixel a frame or along the walk script's path, over anti-aliased input. eval.csv and "
        "eval.json also hold each band's linear PSNR and SSIM, and each shot's region sizes.\n";
  // The same scores shot by shot: a column per shot where the score is measured.
  md << "\n## Per shot\n";
  for (const Field* f : accuracy) {
    if (f->csv == "ms") continue;
    std::vector<const ShotSummary*> measured;
    for (const ShotSummary& s : in.shots)
      for (const Row& r : rows)
        if (r.shot == s.name && !std::isnan(number_of(f->get(r)))) {
          measured.push_back(&s);
          break;
        }
    if (measured.empty()) continue;
    md << "\n### " << f->report << "\n\n";
    std::vector<std::string> headings;
    for (const ShotSummary* s : measured) headings.push_back(s->name);
    headings.push_back("mean");
    table_head(headings);
    for (const std::string& p : order) {
      md << "| " << p << " |";
      for (const ShotSummary* s : measured)
        for (const Row& r : rows)
          if (r.preset == p && r.shot == s->name)
            md << " " << format_number(number_of(f->get(r)), f->decimals) << " |";
      md << " " << format_number(mean_of(p, *f), f->decimals) << " |\n";
    }
  }
  // One column per pass any method has; empty where a preset's method has no such pass.
  md << "\n## B.1: time per pass, ms (mean over shots)\n\n";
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
    for (const ShotSummary& s : in.shots) headings.push_back(s.name);
    headings.push_back("mean");
    table_head(headings);
  }
  for (const std::string& p : order) {
    md << "| " << p << " |";
    for (const ShotSummary& s : in.shots)
      for (const Row& r : rows)
        if (r.preset == p && r.shot == s.name) md << " " << format_number(r.ms, 2) << " |";
    md << " " << format_number(mean_of(p, ms), 2) << " |\n";
  }
  const Field& bytes = field_named("working_bytes");
  md << "\n## B.3: memory per method\n\nThe buffers each method allocates (full-res CoC, "
        "quarter-res colour and CoC, the blur's intermediates), from "
        "`DepthOfField::working_bytes()`.\n\n| preset | MiB |\n|---|---|\n";
  for (const std::string& p : order)
    md << "| " << p << " | " << format_number(mean_of(p, bytes) / (1024.0 * 1024.0), 2) << " |\n";
  if (in.convergence) {
    md << "\n## Convergence of the ground truth\n\nThe truth with K lens samples against one "
          "with 2K from another scrambling of the sequence (no sample shared, so the difference "
          "is the K truth's error plus the smaller one of the 2K), and each preset scored "
          "against both: the largest change of its sRGB PSNR.\n\n"
          "| shot | truth K vs 2K, PSNR sRGB dB | in the halo band | in the near-edge band | "
          "largest change of a preset's PSNR, dB |\n"
          "|---|---|---|---|---|\n";
    for (const ShotSummary& s : in.shots)
      md << "| " << s.name << " | " << format_number(s.truth_k_vs_2k_psnr, 2) << " | "
         << format_number(s.truth_k_vs_2k_halo_psnr, 2) << " | "
         << format_number(s.truth_k_vs_2k_near_psnr, 2) << " | "
         << format_number(s.max_convergence_delta, 3) << " |\n";
  }
  if (in.gallery) {
    md << "\n## Gallery\n\nEach shot's ground truth, sharp frame, every preset and its error "
          "heat map (|error| of the tone-mapped image, 0 black, 0.25 and above white) are in "
          "`gallery/SHOT/`. Crops, each where its band is densest in that shot (the bokeh crop "
          "on its middle highlight), left to right: truth, then";
    for (const std::string& p : in.crop_presets) md << " " << p;
    md << " (each method's medium preset, and each preset that sets a switch away from its "
          "default).\n";
    for (const ShotSummary& s : in.shots) {
      md << "\n### " << s.name << "\n\n![truth](gallery/" << s.name << "/truth.png)\n";
      for (const auto& [what, file] : s.crops)
        md << "\n" << what << ":\n\n![" << what << "](" << file << ")\n";
    }
  }
}

}  // namespace eval

#include "eval/fields.h"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace eval {
namespace {

Field number(std::string csv, std::string group, std::string key, double Row::*member,
             std::string report = {}, int decimals = 2) {
  return {std::move(csv),    std::move(group),
          std::move(key),    [member](const Row& r) { return Value(r.*member); },
          std::move(report), decimals};
}

std::string json_text(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// JSON numbers keep 6 decimals; NaN and infinities (identical images) are null.
std::string json_value(const Value& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return json_text(*s);
  if (const auto* n = std::get_if<std::size_t>(&v)) return std::to_string(*n);
  const double d = std::get<double>(v);
  return std::isfinite(d) ? format_number(d, 6) : "null";
}

std::string csv_value(const Value& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  if (const auto* n = std::get_if<std::size_t>(&v)) return std::to_string(*n);
  if (const auto* d = std::get_if<double>(&v)) return format_number(*d);
  return "";
}

}  // namespace

std::string format_number(double v, int decimals) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s.precision(decimals);
  s << std::fixed << v;
  return s.str();
}

double number_of(const Value& v) {
  if (const auto* n = std::get_if<std::size_t>(&v)) return static_cast<double>(*n);
  if (const auto* d = std::get_if<double>(&v)) return *d;
  return NAN;
}

std::vector<Field> fields(const std::vector<Row>& rows) {
  std::vector<Field> f = {
      {"shot", "", "shot", [](const Row& r) { return Value(r.shot); }},
      {"scene", "", "scene", [](const Row& r) { return Value(r.scene); }},
      {"preset", "", "preset", [](const Row& r) { return Value(r.preset); }},
      {"method", "", "method", [](const Row& r) { return Value(r.method); }},
      number("ms", "", "ms", &Row::ms, "ms", 2),
  };
  // The passes are whatever the methods have: one column each, empty where a method lacks it.
  // A name first met goes just before the next of its row's passes already listed, so the
  // shared passes keep their places around each method's own: coc, downsample, gather, blur,
  // composite.
  std::vector<std::string> passes;
  for (const Row& r : rows) {
    const auto& row_passes = r.passes.passes;
    for (std::size_t i = 0; i < row_passes.size(); ++i) {
      if (std::find(passes.begin(), passes.end(), row_passes[i].name) != passes.end()) continue;
      auto at = passes.end();
      for (std::size_t j = i + 1; j < row_passes.size() && at == passes.end(); ++j)
        at = std::find(passes.begin(), passes.end(), row_passes[j].name);
      passes.insert(at, row_passes[i].name);
    }
  }
  for (const std::string& name : passes) {
    std::string key = name;  // "blur x" is the column blur_x_ms and the key blur_x
    for (char& c : key)
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    f.push_back({key + "_ms", kPassesGroup, key,
                 [name](const Row& r) {
                   for (const postfx::PassTime& p : r.passes.passes)
                     if (p.name == name) return Value(p.ms);
                   return Value();
                 },
                 name, 3});
  }
  const std::vector<Field> rest = {
      {"working_bytes", "", "working_bytes", [](const Row& r) { return Value(r.working_bytes); }},
      // The shot's region sizes, so a band's score can be weighed by what it rests on.
      {"halo_band_pixels", "counts", "halo_band_pixels",
       [](const Row& r) { return Value(r.counts.halo_pixels); }},
      {"near_edge_band_pixels", "counts", "near_edge_band_pixels",
       [](const Row& r) { return Value(r.counts.near_pixels); }},
      {"highlights", "counts", "highlights",
       [](const Row& r) { return Value(r.counts.highlights); }},
      {"flicker_moving_pixels", "counts", "flicker_moving_pixels",
       [](const Row& r) { return Value(r.counts.moving_pixels); }},
      number("psnr_linear_db", "", "psnr_linear_db", &Row::psnr_linear, "PSNR lin dB", 2),
      number("psnr_srgb_db", "", "psnr_srgb_db", &Row::psnr_srgb, "PSNR sRGB dB", 2),
      number("ssim", "", "ssim", &Row::ssim, "SSIM", 4),
      number("halo_band_psnr_srgb_db", "", "halo_band_psnr_srgb_db", &Row::halo_psnr,
             "halo band dB", 2),
      number("halo_band_psnr_linear_db", "", "halo_band_psnr_linear_db", &Row::halo_psnr_linear),
      number("halo_band_ssim", "", "halo_band_ssim", &Row::halo_ssim),
      number("near_edge_band_psnr_srgb_db", "", "near_edge_band_psnr_srgb_db", &Row::near_psnr,
             "near-edge band dB", 2),
      number("near_edge_band_psnr_linear_db", "", "near_edge_band_psnr_linear_db",
             &Row::near_psnr_linear),
      number("near_edge_band_ssim", "", "near_edge_band_ssim", &Row::near_ssim),
      number("bokeh_iou", "bokeh", "iou", &Row::bokeh_iou, "bokeh IoU", 3),
      number("bokeh_asymmetry", "bokeh", "asymmetry", &Row::bokeh_asymmetry, "bokeh asymmetry", 3),
      number("bokeh_ripple", "bokeh", "ripple", &Row::bokeh_ripple, "bokeh ripple", 3),
      number("bokeh_edge_error", "bokeh", "edge_error", &Row::bokeh_edge, "bokeh edge error", 3),
      number("highlight_energy_ratio", "bokeh", "energy_ratio", &Row::highlight_energy,
             "highlight energy / truth", 3),
      number("highlight_truth_iou", "bokeh", "truth_iou", &Row::highlight_iou,
             "highlight IoU vs truth", 3),
      number("flicker_255", "", "flicker_255", &Row::flicker, "flicker (1/255)", 2),
      number("psnr_srgb_2k_db", "", "psnr_srgb_2k_db", &Row::psnr_srgb_2k),
  };
  f.insert(f.end(), rest.begin(), rest.end());
  return f;
}

void write_csv(std::ostream& out, const std::vector<Field>& fields, const std::vector<Row>& rows) {
  for (std::size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << fields[i].csv;
  out << "\n";
  for (const Row& r : rows) {
    for (std::size_t i = 0; i < fields.size(); ++i)
      out << (i ? "," : "") << csv_value(fields[i].get(r));
    out << "\n";
  }
}

void write_json(std::ostream& out, const std::vector<std::pair<std::string, Value>>& header,
                const std::vector<Field>& fields, const std::vector<Row>& rows) {
  out << "{";
  for (const auto& [key, value] : header)
    out << json_text(key) << ": " << json_value(value) << ", ";
  out << "\"rows\": [\n";
  for (std::size_t ri = 0; ri < rows.size(); ++ri) {
    // Consecutive fields of one group make one nested object.
    out << "  {";
    std::string open_group;
    bool first = true, first_in_group = true;
    for (const Field& f : fields) {
      const Value v = f.get(rows[ri]);
      if (f.group != open_group) {
        if (!open_group.empty()) out << "}";
        open_group = f.group;
        if (!open_group.empty()) {
          out << (first ? "" : ", ") << json_text(open_group) << ": {";
          first = false;
          first_in_group = true;
        }
      }
      if (std::holds_alternative<std::monostate>(v)) continue;
      bool& lead = open_group.empty() ? first : first_in_group;
      out << (lead ? "" : ", ") << json_text(f.key) << ": " << json_value(v);
      lead = false;
    }
    if (!open_group.empty()) out << "}";
    out << "}" << (ri + 1 < rows.size() ? ",\n" : "\n");
  }
  out << "]}\n";
}

}  // namespace eval

#include "eval/chart.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace eval {
namespace {

// Where things go: shared by the SVG and the PNG so both draw the same chart.
struct Layout {
  double w = 820, h = 460, left = 70, right = 150, top = 30, bottom = 50;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double sx(double ms) const {
    return left + (std::log10(ms) - x0) / (x1 - x0) * (w - left - right);
  }
  double sy(double v) const { return top + (y1 - v) / (y1 - y0) * (h - top - bottom); }
};

Layout layout_for(const std::vector<ChartPoint>& points, double y_step) {
  Layout l;
  double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
  for (const ChartPoint& p : points) {
    x0 = std::min(x0, std::log10(p.ms));
    x1 = std::max(x1, std::log10(p.ms));
    y0 = std::min(y0, p.value);
    y1 = std::max(y1, p.value);
  }
  l.x0 = x0 - 0.05;
  l.x1 = x1 + 0.05;
  l.y0 = std::floor(y0 / y_step - 0.5) * y_step;
  l.y1 = std::ceil(y1 / y_step + 0.5) * y_step;
  return l;
}

// Label positions that do not cover one another: each label tries above its dot, then below,
// then further out, and keeps the first free place (labels are about 6.5 px a character).
std::vector<std::array<double, 2>> label_positions(const std::vector<ChartPoint>& points,
                                                   const Layout& l) {
  std::vector<std::array<double, 4>> placed;  // x0, y0, x1, y1
  std::vector<std::array<double, 2>> out;
  for (const ChartPoint& p : points) {
    const double x = l.sx(p.ms) + 6, w = 6.5 * static_cast<double>(p.label.size());
    double y = l.sy(p.value) - 6;
    for (const double dy : {-6.0, 14.0, -19.0, 27.0, -32.0, 40.0}) {
      y = l.sy(p.value) + dy;
      const bool free = std::none_of(placed.begin(), placed.end(), [&](const auto& b) {
        return x < b[2] && x + w > b[0] && y - 11 < b[3] && y > b[1];
      });
      if (free) break;
    }
    placed.push_back({x, y - 11, x + w, y});
    out.push_back({x, y});
  }
  return out;
}

const std::array<double, 13> kTicks = {0.1, 0.2, 0.3, 0.5, 1, 2, 3, 5, 10, 20, 30, 50, 100};

std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// One colour per method, by its index in the registry (the first three as before: blue, green,
// purple), so the chart never needs a method's name; more methods take the rest in turn.
std::array<float, 3> colour_of(std::size_t group) {
  constexpr std::array<std::array<float, 3>, 8> kPalette = {{{0.12f, 0.47f, 0.71f},
                                                             {0.17f, 0.63f, 0.17f},
                                                             {0.58f, 0.40f, 0.74f},
                                                             {1.00f, 0.50f, 0.05f},
                                                             {0.55f, 0.34f, 0.29f},
                                                             {0.89f, 0.47f, 0.76f},
                                                             {0.74f, 0.74f, 0.13f},
                                                             {0.09f, 0.75f, 0.81f}}};
  return kPalette[group % kPalette.size()];
}

}  // namespace

std::vector<ChartPoint> pareto_front(std::vector<ChartPoint> points) {
  std::sort(points.begin(), points.end(),
            [](const ChartPoint& a, const ChartPoint& b) { return a.ms < b.ms; });
  std::vector<ChartPoint> front;
  for (const ChartPoint& p : points)
    if (front.empty() || p.value > front.back().value) front.push_back(p);
  return front;
}

std::string chart_svg(const std::vector<ChartPoint>& points, const ChartSpec& spec) {
  const Layout l = layout_for(points, spec.y_step);
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << l.w << "' height='" << l.h
    << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n";
  s << "<line x1='" << l.left << "' y1='" << l.h - l.bottom << "' x2='" << l.w - l.right << "' y2='"
    << l.h - l.bottom << "' stroke='black'/>\n<line x1='" << l.left << "' y1='" << l.top << "' x2='"
    << l.left << "' y2='" << l.h - l.bottom << "' stroke='black'/>\n";
  for (double v = l.y0; v <= l.y1 + 1e-9; v += spec.y_step)
    s << "<text x='" << l.left - 6 << "' y='" << l.sy(v) + 4 << "' text-anchor='end'>" << format(v)
      << "</text>\n";
  for (const double ms : kTicks)
    if (std::log10(ms) >= l.x0 && std::log10(ms) <= l.x1)
      s << "<text x='" << l.sx(ms) << "' y='" << l.h - l.bottom + 16 << "' text-anchor='middle'>"
        << ms << "</text>\n";
  s << "<text x='" << (l.left + l.w - l.right) / 2 << "' y='" << l.h - 12
    << "' text-anchor='middle'>post-FX time per frame, ms (log)</text>\n";
  s << "<text x='" << l.left << "' y='" << l.top - 12 << "'>" << spec.y_label << "</text>\n";
  s << "<polyline fill='none' stroke='#c33' stroke-width='1.5' points='";
  for (const ChartPoint& p : pareto_front(points)) s << l.sx(p.ms) << "," << l.sy(p.value) << " ";
  s << "'/>\n";
  const auto labels = label_positions(points, l);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ChartPoint& p = points[i];
    const auto c = colour_of(p.group);
    s << "<circle cx='" << l.sx(p.ms) << "' cy='" << l.sy(p.value) << "' r='4' fill='rgb("
      << int(c[0] * 255) << "," << int(c[1] * 255) << "," << int(c[2] * 255) << ")'/>\n<text x='"
      << labels[i][0] << "' y='" << labels[i][1] << "'>" << p.label << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

std::string write_chart_png(const std::string& path, const std::vector<ChartPoint>& points,
                            const ChartSpec& spec) {
  namespace ib = OIIO::ImageBufAlgo;
  const Layout l = layout_for(points, spec.y_step);
  OIIO::ImageBuf img(
      OIIO::ImageSpec(static_cast<int>(l.w), static_cast<int>(l.h), 3, OIIO::TypeDesc::UINT8));
  const float white[] = {1, 1, 1}, black[] = {0, 0, 0}, grid[] = {0.9f, 0.9f, 0.9f},
              red[] = {0.8f, 0.2f, 0.2f};
  ib::fill(img, white);
  const auto I = [](double v) { return static_cast<int>(std::lround(v)); };
  for (double v = l.y0; v <= l.y1 + 1e-9; v += spec.y_step)
    ib::render_line(img, I(l.left), I(l.sy(v)), I(l.w - l.right), I(l.sy(v)), grid);
  ib::render_line(img, I(l.left), I(l.h - l.bottom), I(l.w - l.right), I(l.h - l.bottom), black);
  ib::render_line(img, I(l.left), I(l.top), I(l.left), I(l.h - l.bottom), black);
  const std::vector<ChartPoint> front = pareto_front(points);
  for (std::size_t i = 1; i < front.size(); ++i)
    for (int t = 0; t < 2; ++t)  // two pixels wide
      ib::render_line(img, I(l.sx(front[i - 1].ms)), I(l.sy(front[i - 1].value)) + t,
                      I(l.sx(front[i].ms)), I(l.sy(front[i].value)) + t, red);
  for (const ChartPoint& p : points) {
    const auto c = colour_of(p.group);
    const int cx = I(l.sx(p.ms)), cy = I(l.sy(p.value));
    for (int dy = -4; dy <= 4; ++dy)
      for (int dx = -4; dx <= 4; ++dx)
        if (dx * dx + dy * dy <= 16) img.setpixel(cx + dx, cy + dy, c.data(), 3);
  }
  // Text last, so labels stay readable; a missing font loses the labels, not the chart.
  bool text_ok = true;
  const auto text = [&](double x, double y, const std::string& s, ib::TextAlignX ax) {
    text_ok = ib::render_text(img, I(x), I(y), s, 13, "DejaVuSans", black, ax) && text_ok;
  };
  for (double v = l.y0; v <= l.y1 + 1e-9; v += spec.y_step)
    text(l.left - 6, l.sy(v) + 4, format(v), ib::TextAlignX::Right);
  for (const double ms : kTicks)
    if (std::log10(ms) >= l.x0 && std::log10(ms) <= l.x1)
      text(l.sx(ms), l.h - l.bottom + 18, format(ms), ib::TextAlignX::Center);
  text((l.left + l.w - l.right) / 2, l.h - 10, "post-FX time per frame, ms (log)",
       ib::TextAlignX::Center);
  text(l.left, l.top - 12, spec.y_label, ib::TextAlignX::Left);
  const auto labels = label_positions(points, l);
  for (std::size_t i = 0; i < points.size(); ++i)
    text(labels[i][0], labels[i][1], points[i].label, ib::TextAlignX::Left);
  std::string error;
  if (!img.write(path)) error = img.geterror();
  if (error.empty() && !text_ok) error = "written without labels (no DejaVuSans font)";
  return error;
}

}  // namespace eval

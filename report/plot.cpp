// SPDX-License-Identifier: GPL-3.0-or-later
#include "report/plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "report/detail/number.hpp"

namespace fuzzynav::report {
namespace {

constexpr double kTitleFont = 14.0;
constexpr double kLabelFont = 12.0;
constexpr double kTickFont = 11.0;
// Average advance of a sans-serif glyph as a fraction of the font size, to size margins
// without a font engine (generous, so labels never overlap the plot area).
constexpr double kGlyphWidth = 0.62;

double text_width(std::string_view text, double font_size) {
  return kGlyphWidth * font_size * static_cast<double>(text.size());
}

bool finite(double v) { return std::isfinite(v); }

// The nice step (1, 2 or 5 times a power of ten) nearest to span / target_count.
double nice_step(double span, int target_count) {
  const double raw = span / std::max(1, target_count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double residual = raw / magnitude;
  // Boundaries at the geometric means of neighbouring nice values.
  double nice = 10.0;
  if (residual < std::sqrt(2.0))
    nice = 1.0;
  else if (residual < std::sqrt(10.0))
    nice = 2.0;
  else if (residual < std::sqrt(50.0))
    nice = 5.0;
  return nice * magnitude;
}

int decimals_for(double step) {
  // A step of 5e-3 needs 3 decimals; 1e-12 guards against log10(0.1) = -0.99999...
  const int d = static_cast<int>(std::ceil(-std::log10(step) - 1e-12));
  return std::clamp(d, 0, 15);
}

Range widen_degenerate(double min, double max) {
  if (!finite(min) || !finite(max)) return {0.0, 1.0};
  if (min > max) std::swap(min, max);
  if (max - min <= 1e-12 * std::max(1.0, std::fabs(min))) {
    const double half = min == 0.0 ? 1.0 : 0.1 * std::fabs(min);
    return {min - half, max + half};
  }
  return {min, max};
}

std::string dash_array(LineStyle style, double width) {
  switch (style) {
    case LineStyle::Dashed:
      return svg_number(4.0 * width) + " " + svg_number(2.5 * width);
    case LineStyle::Dotted:
      return svg_number(width) + " " + svg_number(1.8 * width);
    case LineStyle::Solid:
      break;
  }
  return {};
}

// Maps data coordinates to pixels within a plot area.
struct Frame {
  double left, top, width, height;
  Range x, y;
  double px(double v) const { return left + (v - x.min) / (x.max - x.min) * width; }
  double py(double v) const { return top + height - (v - y.min) / (y.max - y.min) * height; }
};

void draw_title(SvgDocument& svg, std::string_view title, double center_x, double baseline) {
  if (title.empty()) return;
  svg.element("text",
              {{"x", svg_number(center_x)},
               {"y", svg_number(baseline)},
               {"font-size", svg_number(kTitleFont)},
               {"font-weight", "bold"},
               {"text-anchor", "middle"}},
              title);
}

// Axes box, grid lines (optional), ticks, tick labels and axis titles around `frame`.
void draw_axes(SvgDocument& svg, const Frame& f, const Ticks& xt, const Ticks& yt, const Axis& x_axis,
               const Axis& y_axis, double y_label_width, bool grid) {
  if (grid) {
    svg.open("g", {{"class", "grid"}});
    for (double v : xt.values) svg.line(f.px(v), f.top, f.px(v), f.top + f.height, "#e3e3e3");
    for (double v : yt.values) svg.line(f.left, f.py(v), f.left + f.width, f.py(v), "#e3e3e3");
    svg.close();
  }
  svg.element("rect", {{"x", svg_number(f.left)},
                       {"y", svg_number(f.top)},
                       {"width", svg_number(f.width)},
                       {"height", svg_number(f.height)},
                       {"fill", "none"},
                       {"stroke", "#333333"}});
  svg.open("g", {{"class", "ticks"}, {"font-size", svg_number(kTickFont)}, {"fill", "#222222"}});
  const double bottom = f.top + f.height;
  for (std::size_t i = 0; i < xt.values.size(); ++i) {
    const double v = xt.values[i];
    svg.line(f.px(v), bottom, f.px(v), bottom + 4, "#333333");
    svg.element("text",
                {{"x", svg_number(f.px(v))}, {"y", svg_number(bottom + 16)}, {"text-anchor", "middle"}},
                i < xt.labels.size() ? xt.labels[i] : format_tick(v, xt.decimals));
  }
  for (std::size_t i = 0; i < yt.values.size(); ++i) {
    const double v = yt.values[i];
    svg.line(f.left - 4, f.py(v), f.left, f.py(v), "#333333");
    svg.element("text",
                {{"x", svg_number(f.left - 7)}, {"y", svg_number(f.py(v) + 4)}, {"text-anchor", "end"}},
                i < yt.labels.size() ? yt.labels[i] : format_tick(v, yt.decimals));
  }
  svg.close();
  const std::string x_title = x_axis.title();
  if (!x_title.empty())
    svg.element("text",
                {{"x", svg_number(f.left + f.width / 2)},
                 {"y", svg_number(bottom + 34)},
                 {"font-size", svg_number(kLabelFont)},
                 {"text-anchor", "middle"}},
                x_title);
  const std::string y_title = y_axis.title();
  if (!y_title.empty()) {
    const double x = f.left - y_label_width - 14;
    const double y = f.top + f.height / 2;
    svg.element("text",
                {{"x", svg_number(x)},
                 {"y", svg_number(y)},
                 {"font-size", svg_number(kLabelFont)},
                 {"text-anchor", "middle"},
                 {"transform", "rotate(-90 " + svg_number(x) + " " + svg_number(y) + ")"}},
                y_title);
  }
}

double widest_label(const Ticks& ticks) {
  double widest = 0.0;
  for (std::size_t i = 0; i < ticks.values.size(); ++i)
    widest = std::max(
        widest,
        text_width(i < ticks.labels.size() ? ticks.labels[i] : format_tick(ticks.values[i], ticks.decimals),
                   kTickFont));
  return widest;
}

// The chart with its x values replaced by their base-10 logarithms (x <= 0: NaN, not drawn) and
// the x range fixed to the logarithm of the fixed or data range.
LineChart log_x_chart(const LineChart& chart) {
  LineChart log_chart = chart;
  const auto to_log = [](double x) { return x > 0.0 && std::isfinite(x) ? std::log10(x) : std::nan(""); };
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Series& s : log_chart.series)
    for (auto& p : s.points) {
      p.first = to_log(p.first);
      if (std::isfinite(p.first) && std::isfinite(p.second)) {
        lo = std::min(lo, p.first);
        hi = std::max(hi, p.first);
      }
    }
  for (Marker& m : log_chart.x_markers) m.value = to_log(m.value);
  if (chart.x.range && chart.x.range->min > 0.0 && chart.x.range->max > chart.x.range->min) {
    lo = std::log10(chart.x.range->min);
    hi = std::log10(chart.x.range->max);
  }
  if (!(lo <= hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (hi - lo < 1e-9) {  // one x value: half a decade either side
    lo -= 0.5;
    hi += 0.5;
  }
  log_chart.x.range = Range{lo, hi};
  log_chart.x.log = false;
  return log_chart;
}

std::string clip_rect(SvgDocument& svg, const Frame& f) {
  const std::string id = svg.unique_id("clip");
  svg.open("defs");
  svg.open("clipPath", {{"id", id}});
  svg.element("rect", {{"x", svg_number(f.left)},
                       {"y", svg_number(f.top)},
                       {"width", svg_number(f.width)},
                       {"height", svg_number(f.height)}});
  svg.close();
  svg.close();
  return id;
}

// The data range over every finite coordinate of the chart's series (and markers).
template <typename Pick>
std::optional<Range> data_range(const LineChart& chart, Pick pick, const std::vector<Marker>& markers) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Series& s : chart.series)
    for (const auto& p : s.points)
      if (finite(p.first) && finite(p.second)) {
        lo = std::min(lo, pick(p));
        hi = std::max(hi, pick(p));
      }
  for (const Marker& m : markers)
    if (finite(m.value)) {
      lo = std::min(lo, m.value);
      hi = std::max(hi, m.value);
    }
  if (!(lo <= hi)) return std::nullopt;
  return Range{lo, hi};
}

Range resolve(const Axis& axis, const std::optional<Range>& data) {
  if (axis.range && finite(axis.range->min) && finite(axis.range->max) && axis.range->min < axis.range->max)
    return *axis.range;
  if (!data) return {0.0, 1.0};
  return nice_range(data->min, data->max);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Ticks nice_ticks(double min, double max, int target_count) {
  const Range r = widen_degenerate(min, max);
  Ticks ticks;
  ticks.step = nice_step(r.max - r.min, target_count);
  ticks.decimals = decimals_for(ticks.step);
  // Tolerance of a millionth of a step so that range ends on a tick (e.g. 1.57 vs 1.5) are
  // judged correctly despite rounding in the division.
  const double first = std::ceil(r.min / ticks.step - 1e-6);
  const double last = std::floor(r.max / ticks.step + 1e-6);
  for (double k = first; k <= last; k += 1.0) {
    double v = k * ticks.step;
    if (std::fabs(v) < 1e-9 * ticks.step) v = 0.0;
    ticks.values.push_back(v);
  }
  return ticks;
}

Ticks log_ticks(double log_min, double log_max) {
  Ticks ticks;
  if (!(std::isfinite(log_min) && std::isfinite(log_max) && log_min < log_max)) return ticks;
  const double tolerance = 1e-9 * std::max(1.0, log_max - log_min);
  const bool sparse = log_max - log_min < 3.0;
  std::vector<double> multiples = sparse ? std::vector<double>{1.0, 2.0, 5.0} : std::vector<double>{1.0};
  // Very long ranges: every n-th decade, so that labels do not overlap.
  const int every = std::max(1, static_cast<int>(std::ceil((log_max - log_min) / 10.0)));
  for (int k = static_cast<int>(std::floor(log_min)) - 1; k <= static_cast<int>(std::ceil(log_max)); ++k) {
    if (!sparse && k % every != 0) continue;
    for (double m : multiples) {
      const double v = k + std::log10(m);
      if (v < log_min - tolerance || v > log_max + tolerance) continue;
      char label[32];
      std::snprintf(label, sizeof label, "%g", m * std::pow(10.0, k));
      ticks.values.push_back(v);
      ticks.labels.push_back(label);
    }
  }
  ticks.step = 1.0;
  return ticks;
}

Range nice_range(double min, double max, int target_count) {
  const Range r = widen_degenerate(min, max);
  const double step = nice_step(r.max - r.min, target_count);
  return {std::floor(r.min / step + 1e-9) * step, std::ceil(r.max / step - 1e-9) * step};
}

std::string format_tick(double value, int decimals) {
  // "-0", "-0.00": no negative sign on a tick value that rounds to zero.
  return detail::without_negative_zero(detail::fixed_text(value, decimals));
}

std::string Axis::title() const {
  if (unit.empty()) return label;
  if (label.empty()) return "[" + unit + "]";
  return label + " [" + unit + "]";
}

const std::vector<std::string>& palette() {
  // Okabe & Ito's colour-blind-safe set first, then further distinct hues.
  static const std::vector<std::string> colors = {"#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00",
                                                  "#56b4e9", "#000000", "#f0e442", "#8c564b", "#7f7f7f"};
  return colors;
}

Range x_range(const LineChart& chart) {
  return resolve(chart.x, data_range(
                              chart, [](const auto& p) { return p.first; }, chart.x_markers));
}

Range y_range(const LineChart& chart) {
  return resolve(chart.y, data_range(
                              chart, [](const auto& p) { return p.second; }, chart.y_markers));
}

void draw(SvgDocument& svg, const LineChart& input, double left, double top, Size size) {
  const LineChart log_chart = input.x.log ? log_x_chart(input) : LineChart{};
  const LineChart& chart = input.x.log ? log_chart : input;
  const Range xr = x_range(chart);
  const Range yr = y_range(chart);
  const Ticks xt = input.x.log ? log_ticks(xr.min, xr.max)
                               : nice_ticks(xr.min, xr.max, std::max(2, static_cast<int>(size.width / 90)));
  const Ticks yt = nice_ticks(yr.min, yr.max, std::max(2, static_cast<int>(size.height / 60)));

  double legend_width = 0.0;
  std::size_t legend_entries = 0;
  if (chart.legend)
    for (const Series& s : chart.series)
      if (!s.name.empty()) {
        legend_width = std::max(legend_width, 34.0 + text_width(s.name, kTickFont));
        ++legend_entries;
      }
  const double y_label_width = widest_label(yt);
  const double margin_left = y_label_width + 12 + (chart.y.title().empty() ? 0 : 20);
  const double margin_top = chart.title.empty() ? 12 : 30;
  const double margin_bottom = chart.x.title().empty() ? 26 : 44;
  const double margin_right = legend_entries > 0 ? legend_width + 16 : 14;
  Frame f{left + margin_left,
          top + margin_top,
          std::max(10.0, size.width - margin_left - margin_right),
          std::max(10.0, size.height - margin_top - margin_bottom),
          xr,
          yr};

  svg.open("g", {{"class", "line-chart"}});
  draw_title(svg, chart.title, left + size.width / 2, top + 19);
  draw_axes(svg, f, xt, yt, chart.x, chart.y, y_label_width, true);

  const std::string clip = clip_rect(svg, f);
  svg.open("g", {{"clip-path", "url(#" + clip + ")"}});
  for (const Marker& m : chart.x_markers)
    if (finite(m.value)) {
      svg.element("line", {{"x1", svg_number(f.px(m.value))},
                           {"y1", svg_number(f.top)},
                           {"x2", svg_number(f.px(m.value))},
                           {"y2", svg_number(f.top + f.height)},
                           {"stroke", m.color},
                           {"stroke-dasharray", "3 3"}});
      if (!m.label.empty())
        svg.element("text",
                    {{"x", svg_number(f.px(m.value) + 3)},
                     {"y", svg_number(f.top + 12)},
                     {"font-size", svg_number(kTickFont)},
                     {"fill", m.color}},
                    m.label);
    }
  for (const Marker& m : chart.y_markers)
    if (finite(m.value)) {
      svg.element("line", {{"x1", svg_number(f.left)},
                           {"y1", svg_number(f.py(m.value))},
                           {"x2", svg_number(f.left + f.width)},
                           {"y2", svg_number(f.py(m.value))},
                           {"stroke", m.color},
                           {"stroke-dasharray", "3 3"}});
      if (!m.label.empty())
        svg.element("text",
                    {{"x", svg_number(f.left + 4)},
                     {"y", svg_number(f.py(m.value) - 3)},
                     {"font-size", svg_number(kTickFont)},
                     {"fill", m.color}},
                    m.label);
    }
  std::size_t color_index = 0;
  std::vector<std::string> colors;
  for (const Series& s : chart.series) {
    const std::string color = s.color.empty() ? palette()[color_index++ % palette().size()] : s.color;
    colors.push_back(color);
    SvgAttributes style = {{"fill", "none"},
                           {"stroke", color},
                           {"stroke-width", svg_number(s.width)},
                           {"stroke-linejoin", "round"}};
    const std::string dash = dash_array(s.style, s.width);
    if (!dash.empty()) style.emplace_back("stroke-dasharray", dash);
    if (!s.name.empty()) style.emplace_back("data-series", s.name);
    svg.open("g", style);
    // One polyline per run of finite points.
    std::string points;
    std::size_t count = 0;
    const auto flush = [&] {
      if (count >= 2) svg.element("polyline", {{"points", points}});
      if (count == 1) {  // a single point: a dot, so that isolated samples stay visible
        const auto comma = points.find(',');
        svg.element("circle", {{"cx", points.substr(0, comma)},
                               {"cy", points.substr(comma + 1)},
                               {"r", svg_number(s.width)},
                               {"fill", color}});
      }
      points.clear();
      count = 0;
    };
    for (const auto& [x, y] : s.points) {
      if (!finite(x) || !finite(y)) {
        flush();
        continue;
      }
      // Far outside points are pulled in so that huge values cannot overflow a renderer;
      // the clip path hides the part outside the plot area either way.
      const double px = std::clamp(f.px(x), f.left - 10 * f.width, f.left + 11 * f.width);
      const double py = std::clamp(f.py(y), f.top - 10 * f.height, f.top + 11 * f.height);
      if (count > 0) points += ' ';
      points += svg_number(px) + "," + svg_number(py);
      ++count;
    }
    flush();
    svg.close();
  }
  svg.close();  // clipped group

  if (legend_entries > 0) {
    const double lx = f.left + f.width + 12;
    double ly = f.top + 4;
    svg.open("g", {{"class", "legend"}, {"font-size", svg_number(kTickFont)}});
    for (std::size_t k = 0; k < chart.series.size(); ++k) {
      const Series& s = chart.series[k];
      if (s.name.empty()) continue;
      SvgAttributes line = {{"x1", svg_number(lx)},      {"y1", svg_number(ly + 6)},
                            {"x2", svg_number(lx + 24)}, {"y2", svg_number(ly + 6)},
                            {"stroke", colors[k]},       {"stroke-width", svg_number(s.width)}};
      const std::string dash = dash_array(s.style, s.width);
      if (!dash.empty()) line.emplace_back("stroke-dasharray", dash);
      svg.element("line", line);
      svg.element("text", {{"x", svg_number(lx + 30)}, {"y", svg_number(ly + 10)}}, s.name);
      ly += 17;
    }
    svg.close();
  }
  svg.close();  // line-chart
}

std::string render_svg(const LineChart& chart, Size size) {
  SvgDocument svg(size.width, size.height);
  svg.set_title(chart.title);
  svg.rect(0, 0, size.width, size.height, "white");
  draw(svg, chart, 0, 0, size);
  return svg.str();
}

std::string render_svg_grid(const std::vector<LineChart>& charts, int columns, Size cell,
                            std::string_view title) {
  columns = std::max(1, std::min<int>(columns, std::max<int>(1, static_cast<int>(charts.size()))));
  const int rows = static_cast<int>((charts.size() + static_cast<std::size_t>(columns) - 1) / columns);
  const double header = title.empty() ? 0.0 : 32.0;
  SvgDocument svg(columns * cell.width, std::max(1, rows) * cell.height + header);
  svg.set_title(title);
  svg.rect(0, 0, svg.width(), svg.height(), "white");
  if (!title.empty()) {
    svg.element("text",
                {{"x", svg_number(svg.width() / 2)},
                 {"y", "22"},
                 {"font-size", svg_number(kTitleFont + 2)},
                 {"font-weight", "bold"},
                 {"text-anchor", "middle"}},
                title);
  }
  for (std::size_t k = 0; k < charts.size(); ++k) {
    const double left = static_cast<double>(k % columns) * cell.width;
    const double top = header + static_cast<double>(k / columns) * cell.height;
    draw(svg, charts[k], left, top, cell);
  }
  return svg.str();
}

// ---------------------------------------------------------------------------------------------
// Bar charts

void draw(SvgDocument& svg, const BarChart& chart, double left, double top, Size size) {
  const std::size_t n = chart.categories.size();
  double lo = 0.0, hi = 0.0;
  bool any = false;
  for (const BarSeries& s : chart.series)
    for (double v : s.values)
      if (finite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        any = true;
      }
  Range yr = any && hi > lo ? nice_range(lo, hi) : Range{0.0, 1.0};
  if (chart.y.range && finite(chart.y.range->min) && finite(chart.y.range->max) &&
      chart.y.range->min < chart.y.range->max)
    yr = *chart.y.range;
  const Ticks yt = nice_ticks(yr.min, yr.max, std::max(2, static_cast<int>(size.height / 60)));
  Ticks xt;  // one tick per category, at its centre, labelled with its name
  for (std::size_t i = 0; i < n; ++i) {
    xt.values.push_back(static_cast<double>(i) + 0.5);
    xt.labels.push_back(chart.categories[i]);
  }

  double legend_width = 0.0;
  std::size_t legend_entries = 0;
  if (chart.legend)
    for (const BarSeries& s : chart.series)
      if (!s.name.empty()) {
        legend_width = std::max(legend_width, 30.0 + text_width(s.name, kTickFont));
        ++legend_entries;
      }
  const double y_label_width = widest_label(yt);
  const double margin_left = y_label_width + 12 + (chart.y.title().empty() ? 0 : 20);
  const double margin_top = chart.title.empty() ? 12 : 30;
  const double margin_bottom = chart.category_label.empty() ? 26 : 44;
  const double margin_right = legend_entries > 0 ? legend_width + 16 : 14;
  const Frame f{left + margin_left,
                top + margin_top,
                std::max(10.0, size.width - margin_left - margin_right),
                std::max(10.0, size.height - margin_top - margin_bottom),
                Range{0.0, std::max<double>(1.0, static_cast<double>(n))},
                yr};

  svg.open("g", {{"class", "bar-chart"}});
  draw_title(svg, chart.title, left + size.width / 2, top + 19);
  svg.open("g", {{"class", "grid"}});
  for (double v : yt.values) svg.line(f.left, f.py(v), f.left + f.width, f.py(v), "#e3e3e3");
  svg.close();
  Axis x_axis;
  x_axis.label = chart.category_label;
  draw_axes(svg, f, xt, yt, x_axis, chart.y, y_label_width, false);

  const std::size_t m = std::max<std::size_t>(1, chart.series.size());
  const double group = 0.8;  // of a category's width
  const double bar = group / static_cast<double>(m);
  const double base = f.py(std::clamp(0.0, yr.min, yr.max));
  std::vector<std::string> colors;
  for (std::size_t k = 0; k < chart.series.size(); ++k) {
    const BarSeries& s = chart.series[k];
    const std::string color = s.color.empty() ? palette()[k % palette().size()] : s.color;
    colors.push_back(color);
    SvgAttributes group_attributes{{"fill", color}};
    if (!s.name.empty()) group_attributes.emplace_back("data-series", s.name);
    svg.open("g", group_attributes);
    for (std::size_t i = 0; i < n && i < s.values.size(); ++i) {
      const double v = s.values[i];
      if (!finite(v)) continue;
      const double x0 = f.px(static_cast<double>(i) + (1.0 - group) / 2 + bar * static_cast<double>(k));
      const double x1 = f.px(static_cast<double>(i) + (1.0 - group) / 2 + bar * static_cast<double>(k + 1));
      const double y = f.py(std::clamp(v, yr.min, yr.max));
      svg.element("rect", {{"x", svg_number(x0 + 0.5)},
                           {"y", svg_number(std::min(y, base))},
                           {"width", svg_number(std::max(0.5, x1 - x0 - 1.0))},
                           {"height", svg_number(std::fabs(base - y))}});
      if (chart.value_decimals >= 0)
        svg.element("text",
                    {{"x", svg_number((x0 + x1) / 2)},
                     {"y", svg_number(std::min(y, base) - 3)},
                     {"font-size", svg_number(kTickFont - 1)},
                     {"fill", "#222222"},
                     {"text-anchor", "middle"}},
                    format_tick(v, chart.value_decimals));
    }
    svg.close();
  }
  if (legend_entries > 0) {
    const double lx = f.left + f.width + 12;
    double ly = f.top + 4;
    svg.open("g", {{"class", "legend"}, {"font-size", svg_number(kTickFont)}});
    for (std::size_t k = 0; k < chart.series.size(); ++k) {
      if (chart.series[k].name.empty()) continue;
      svg.element("rect", {{"x", svg_number(lx)},
                           {"y", svg_number(ly)},
                           {"width", "18"},
                           {"height", "11"},
                           {"fill", colors[k]}});
      svg.element("text", {{"x", svg_number(lx + 24)}, {"y", svg_number(ly + 10)}}, chart.series[k].name);
      ly += 17;
    }
    svg.close();
  }
  svg.close();  // bar-chart
}

std::string render_svg(const BarChart& chart, Size size) {
  SvgDocument svg(size.width, size.height);
  svg.set_title(chart.title);
  svg.rect(0, 0, size.width, size.height, "white");
  draw(svg, chart, 0, 0, size);
  return svg.str();
}

std::string render_svg_grid(const std::vector<BarChart>& charts, int columns, Size cell,
                            std::string_view title) {
  columns = std::max(1, std::min<int>(columns, std::max<int>(1, static_cast<int>(charts.size()))));
  const int rows = static_cast<int>((charts.size() + static_cast<std::size_t>(columns) - 1) / columns);
  const double header = title.empty() ? 0.0 : 32.0;
  SvgDocument svg(columns * cell.width, std::max(1, rows) * cell.height + header);
  svg.set_title(title);
  svg.rect(0, 0, svg.width(), svg.height(), "white");
  if (!title.empty())
    svg.element("text",
                {{"x", svg_number(svg.width() / 2)},
                 {"y", "22"},
                 {"font-size", svg_number(kTitleFont + 2)},
                 {"font-weight", "bold"},
                 {"text-anchor", "middle"}},
                title);
  for (std::size_t k = 0; k < charts.size(); ++k)
    draw(svg, charts[k], static_cast<double>(k % columns) * cell.width,
         header + static_cast<double>(k / columns) * cell.height, cell);
  return svg.str();
}

// ---------------------------------------------------------------------------------------------
// Surfaces

namespace {

void check(const Surface& s) {
  const auto increasing = [](const std::vector<double>& v) {
    if (v.size() < 2) return false;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (!finite(v[k])) return false;
      if (k > 0 && !(v[k] > v[k - 1])) return false;
    }
    return true;
  };
  if (!increasing(s.xs))
    throw std::invalid_argument("surface: xs must be finite and strictly increasing (>= 2)");
  if (!increasing(s.ys))
    throw std::invalid_argument("surface: ys must be finite and strictly increasing (>= 2)");
  if (s.values.size() != s.xs.size() * s.ys.size())
    throw std::invalid_argument("surface: values must hold xs.size() * ys.size() samples");
}

double at(const Surface& s, std::size_t i, std::size_t j) { return s.values[j * s.xs.size() + i]; }

struct Rgb {
  double r, g, b;
};

}  // namespace

std::string colormap(double t) {
  // Nine anchors sampled from matplotlib's "viridis" (van der Walt & Smith, 2015), linearly
  // interpolated in sRGB: dark blue (low) to yellow (high), ordered in lightness.
  static constexpr std::array<Rgb, 9> anchors = {{{68, 1, 84},
                                                  {71, 44, 122},
                                                  {59, 81, 139},
                                                  {44, 113, 142},
                                                  {33, 144, 141},
                                                  {39, 173, 129},
                                                  {92, 200, 99},
                                                  {170, 220, 50},
                                                  {253, 231, 37}}};
  if (!finite(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(anchors.size() - 1);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(t), anchors.size() - 2);
  const double u = t - static_cast<double>(k);
  const Rgb& a = anchors[k];
  const Rgb& b = anchors[k + 1];
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x",
                static_cast<unsigned>(std::lround(a.r + u * (b.r - a.r))),
                static_cast<unsigned>(std::lround(a.g + u * (b.g - a.g))),
                static_cast<unsigned>(std::lround(a.b + u * (b.b - a.b))));
  return buffer;
}

Range value_range(const Surface& surface) {
  if (surface.value.range && finite(surface.value.range->min) && finite(surface.value.range->max) &&
      surface.value.range->min < surface.value.range->max)
    return *surface.value.range;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (double v : surface.values)
    if (finite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo <= hi)) return {0.0, 1.0};
  return widen_degenerate(lo, hi);
}

std::vector<double> contour_levels(const Surface& surface) {
  std::vector<double> levels;
  if (!surface.contour_levels.empty()) {
    for (double v : surface.contour_levels)
      if (finite(v)) levels.push_back(v);
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    return levels;
  }
  if (surface.contour_count <= 0) return levels;
  const Range r = value_range(surface);
  for (double v : nice_ticks(r.min, r.max, surface.contour_count).values)
    if (v > r.min && v < r.max) levels.push_back(v);  // a level at the extreme is a point, not a line
  return levels;
}

std::vector<Segment> contour_segments(const Surface& s, double level) {
  check(s);
  std::vector<Segment> segments;
  if (!finite(level)) return segments;
  // Corner order: 0 = (i, j), 1 = (i+1, j), 2 = (i+1, j+1), 3 = (i, j+1); edge e joins corners
  // e and e+1 (mod 4).
  for (std::size_t j = 0; j + 1 < s.ys.size(); ++j) {
    for (std::size_t i = 0; i + 1 < s.xs.size(); ++i) {
      const std::array<double, 4> v = {at(s, i, j), at(s, i + 1, j), at(s, i + 1, j + 1), at(s, i, j + 1)};
      if (!std::all_of(v.begin(), v.end(), finite)) continue;
      const std::array<double, 4> cx = {s.xs[i], s.xs[i + 1], s.xs[i + 1], s.xs[i]};
      const std::array<double, 4> cy = {s.ys[j], s.ys[j], s.ys[j + 1], s.ys[j + 1]};
      int mask = 0;
      for (int k = 0; k < 4; ++k)
        if (v[k] >= level) mask |= 1 << k;
      if (mask == 0 || mask == 15) continue;
      // The crossing point on edge e (its corners lie on opposite sides of the level).
      const auto cross = [&](int e) {
        const int a = e;
        const int b = (e + 1) % 4;
        const double t = (level - v[a]) / (v[b] - v[a]);
        return std::pair{cx[a] + t * (cx[b] - cx[a]), cy[a] + t * (cy[b] - cy[a])};
      };
      std::vector<int> edges;  // edges whose corners differ, in order 0..3
      for (int e = 0; e < 4; ++e) {
        const bool above_a = (mask >> e) & 1;
        const bool above_b = (mask >> ((e + 1) % 4)) & 1;
        if (above_a != above_b) edges.push_back(e);
      }
      const auto add = [&](int e1, int e2) {
        const auto [x1, y1] = cross(e1);
        const auto [x2, y2] = cross(e2);
        segments.push_back({x1, y1, x2, y2});
      };
      if (edges.size() == 2) {
        add(edges[0], edges[1]);
      } else if (edges.size() == 4) {
        // Saddle (mask 5 or 10): the centre value decides whether the two "above" corners are
        // connected through the middle.
        const double centre = 0.25 * (v[0] + v[1] + v[2] + v[3]);
        const bool centre_above = centre >= level;
        const bool corner0_above = mask & 1;
        if (centre_above == corner0_above) {
          // corner 0's region joins the centre: cut off corners 1 and 3
          add(0, 1);
          add(2, 3);
        } else {
          // cut off corners 0 and 2
          add(3, 0);
          add(1, 2);
        }
      }
    }
  }
  return segments;
}

void draw(SvgDocument& svg, const Surface& surface, double left, double top, Size size) {
  check(surface);
  const Range xr{surface.xs.front(), surface.xs.back()};
  const Range yr{surface.ys.front(), surface.ys.back()};
  const Range vr = value_range(surface);
  const Ticks xt = nice_ticks(xr.min, xr.max, std::max(2, static_cast<int>(size.width / 100)));
  const Ticks yt = nice_ticks(yr.min, yr.max, std::max(2, static_cast<int>(size.height / 70)));
  const Ticks vt = nice_ticks(vr.min, vr.max, std::max(2, static_cast<int>(size.height / 60)));

  const double y_label_width = widest_label(yt);
  const double bar_label_width = widest_label(vt);
  const double margin_left = y_label_width + 12 + (surface.y.title().empty() ? 0 : 20);
  const double margin_top = (surface.title.empty() ? 12 : 30) + (surface.subtitle.empty() ? 0 : 18);
  const double margin_bottom = surface.x.title().empty() ? 26 : 44;
  const double bar_width = 16;
  const double margin_right = 18 + bar_width + 8 + bar_label_width + (surface.value.title().empty() ? 8 : 26);
  Frame f{left + margin_left,
          top + margin_top,
          std::max(10.0, size.width - margin_left - margin_right),
          std::max(10.0, size.height - margin_top - margin_bottom),
          xr,
          yr};

  svg.open("g", {{"class", "surface"}});
  draw_title(svg, surface.title, left + size.width / 2, top + 19);
  if (!surface.subtitle.empty())
    svg.element("text",
                {{"x", svg_number(left + size.width / 2)},
                 {"y", svg_number(top + (surface.title.empty() ? 17 : 37))},
                 {"font-size", svg_number(kTickFont)},
                 {"fill", "#333333"},
                 {"text-anchor", "middle"},
                 {"class", "subtitle"}},
                surface.subtitle);

  // Cells: each sample coloured over the rectangle up to the midpoints to its neighbours.
  const auto edges = [](const std::vector<double>& c) {
    std::vector<double> e(c.size() + 1);
    e.front() = c.front();
    e.back() = c.back();
    for (std::size_t k = 1; k < c.size(); ++k) e[k] = 0.5 * (c[k - 1] + c[k]);
    return e;
  };
  const std::vector<double> xe = edges(surface.xs);
  const std::vector<double> ye = edges(surface.ys);
  svg.open("g", {{"class", "cells"}, {"shape-rendering", "crispEdges"}});
  for (std::size_t j = 0; j < surface.ys.size(); ++j) {
    for (std::size_t i = 0; i < surface.xs.size(); ++i) {
      const double v = at(surface, i, j);
      const double x0 = f.px(xe[i]);
      const double x1 = f.px(xe[i + 1]);
      const double y0 = f.py(ye[j + 1]);
      const double y1 = f.py(ye[j]);
      const std::string fill =
          finite(v) ? colormap((v - vr.min) / (vr.max - vr.min)) : std::string("#bbbbbb");
      svg.element("rect", {{"x", svg_number(x0)},
                           {"y", svg_number(y0)},
                           {"width", svg_number(x1 - x0)},
                           {"height", svg_number(y1 - y0)},
                           {"fill", fill}});
    }
  }
  svg.close();

  const std::vector<double> levels = contour_levels(surface);
  svg.open("g", {{"class", "contours"},
                 {"fill", "none"},
                 {"stroke", "#111111"},
                 {"stroke-opacity", "0.65"},
                 {"stroke-width", "0.9"}});
  for (double level : levels) {
    std::string d;
    for (const Segment& seg : contour_segments(surface, level)) {
      d += "M" + svg_number(f.px(seg.x1)) + " " + svg_number(f.py(seg.y1)) + "L" + svg_number(f.px(seg.x2)) +
           " " + svg_number(f.py(seg.y2));
    }
    if (!d.empty()) svg.element("path", {{"d", d}, {"data-level", format_tick(level, vt.decimals + 1)}});
  }
  svg.close();

  draw_axes(svg, f, xt, yt, surface.x, surface.y, y_label_width, false);

  // Colour bar with the contour levels marked on it.
  const double bx = f.left + f.width + 18;
  constexpr int kBarSteps = 64;
  svg.open("g", {{"class", "colorbar"}, {"shape-rendering", "crispEdges"}});
  for (int k = 0; k < kBarSteps; ++k) {
    const double y0 = f.top + f.height * (1.0 - static_cast<double>(k + 1) / kBarSteps);
    svg.element("rect", {{"x", svg_number(bx)},
                         {"y", svg_number(y0)},
                         {"width", svg_number(bar_width)},
                         {"height", svg_number(f.height / kBarSteps + 0.5)},
                         {"fill", colormap((k + 0.5) / kBarSteps)}});
  }
  svg.close();
  svg.element("rect", {{"x", svg_number(bx)},
                       {"y", svg_number(f.top)},
                       {"width", svg_number(bar_width)},
                       {"height", svg_number(f.height)},
                       {"fill", "none"},
                       {"stroke", "#333333"}});
  const auto bar_y = [&](double v) { return f.top + f.height * (1.0 - (v - vr.min) / (vr.max - vr.min)); };
  for (double level : levels)
    if (level >= vr.min && level <= vr.max)
      svg.line(bx, bar_y(level), bx + bar_width, bar_y(level), "#111111", 0.8);
  svg.open("g", {{"font-size", svg_number(kTickFont)}, {"fill", "#222222"}});
  for (double v : vt.values) {
    svg.line(bx + bar_width, bar_y(v), bx + bar_width + 4, bar_y(v), "#333333");
    svg.element("text", {{"x", svg_number(bx + bar_width + 7)}, {"y", svg_number(bar_y(v) + 4)}},
                format_tick(v, vt.decimals));
  }
  svg.close();
  const std::string value_title = surface.value.title();
  if (!value_title.empty()) {
    const double x = bx + bar_width + 10 + bar_label_width + 12;
    const double y = f.top + f.height / 2;
    svg.element("text",
                {{"x", svg_number(x)},
                 {"y", svg_number(y)},
                 {"font-size", svg_number(kLabelFont)},
                 {"text-anchor", "middle"},
                 {"transform", "rotate(-90 " + svg_number(x) + " " + svg_number(y) + ")"}},
                value_title);
  }
  svg.close();
}

std::string render_svg(const Surface& surface, Size size) {
  SvgDocument svg(size.width, size.height);
  svg.set_title(surface.title);
  svg.rect(0, 0, size.width, size.height, "white");
  draw(svg, surface, 0, 0, size);
  return svg.str();
}

}  // namespace fuzzynav::report

// SPDX-License-Identifier: GPL-3.0-or-later
// Plots as standalone SVG: line charts with several series, and colour maps with contour lines
// (a control surface, like MATLAB's gensurf). Built on report/svg.hpp; no other dependency.
//
// A LineChart is plain data (series of (x, y) points, axis labels with units, optional fixed
// ranges) rendered by `render_svg`, or drawn into a region of a larger SvgDocument with `draw`
// (several panels in one figure: `render_svg_grid`). Non-finite points break a line instead of
// corrupting the document; a chart without data still renders its axes.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "report/svg.hpp"

namespace fuzzynav::report {

struct Range {
  double min = 0.0;
  double max = 1.0;
};

// ---------------------------------------------------------------------------------------------
// Axis ticks: steps of 1, 2 or 5 times a power of ten, about `target_count` intervals.

struct Ticks {
  std::vector<double> values;  // inside [min, max], ascending
  double step = 1.0;
  int decimals = 0;  // digits after the point that label every tick exactly
  // When set (one per value), the ticks' labels: a log axis's values, a bar chart's categories.
  std::vector<std::string> labels;
};

// Ticks inside the fixed range [min, max] (min < max, both finite).
Ticks nice_ticks(double min, double max, int target_count = 6);
// [min, max] widened outwards to multiples of the nice step (for ranges taken from data).
// A degenerate range (min == max) is widened around its value first.
Range nice_range(double min, double max, int target_count = 6);
// A tick label with `decimals` digits after the point; never "-0".
std::string format_tick(double value, int decimals);
// Ticks of a base-10 log axis over [log_min, log_max] (exponents): at every power of ten, and at
// 2 and 5 times them when the range spans fewer than three decades; labelled with the values
// ("0.01", "0.02", "1e+06").
Ticks log_ticks(double log_min, double log_max);

// ---------------------------------------------------------------------------------------------
// Line charts

enum class LineStyle { Solid, Dashed, Dotted };

struct Series {
  std::string name;                               // legend entry; empty = not in the legend
  std::vector<std::pair<double, double>> points;  // (x, y) in drawing order; NaN breaks the line
  std::string color;                              // any SVG colour; empty = next palette colour
  double width = 1.5;
  LineStyle style = LineStyle::Solid;
};

struct Axis {
  std::string label;           // e.g. "time"
  std::string unit;            // e.g. "s": the axis reads "time [s]"
  std::optional<Range> range;  // fixed range; absent = the data's range, widened to nice ticks
  // A base-10 logarithmic axis (the x axis of line charts): points with x <= 0 are not drawn,
  // the range (fixed, or the data's) is in data units.
  bool log = false;
  std::string title() const;  // "label [unit]", or just the label without a unit
};

// A vertical (on the x axis) or horizontal (on the y axis) reference line, e.g. an event time.
struct Marker {
  double value = 0.0;
  std::string label;
  std::string color = "#555555";
};

struct LineChart {
  std::string title;
  Axis x;
  Axis y;
  std::vector<Series> series;
  std::vector<Marker> x_markers;
  std::vector<Marker> y_markers;
  bool legend = true;  // a legend of the named series, right of the plot area
};

struct Size {
  double width = 640.0;
  double height = 400.0;
};

// The ranges a chart is drawn with (fixed ones as given, others from the data).
Range x_range(const LineChart& chart);
Range y_range(const LineChart& chart);

std::string render_svg(const LineChart& chart, Size size = {});
// Several charts in one document, `columns` per row, each in a `cell`, under an optional title.
std::string render_svg_grid(const std::vector<LineChart>& charts, int columns, Size cell = {},
                            std::string_view title = {});
// Draws the chart into the region (left, top, size) of `svg`.
void draw(SvgDocument& svg, const LineChart& chart, double left, double top, Size size);

// The default series colours, in order (colour-blind-distinguishable first four).
const std::vector<std::string>& palette();

// ---------------------------------------------------------------------------------------------
// Bar charts: categories on the x axis (e.g. difficulty buckets), a bar per series in each

struct BarSeries {
  std::string name;            // legend entry
  std::string color;           // empty = next palette colour
  std::vector<double> values;  // one per category; NaN = no bar (no data)
};

struct BarChart {
  std::string title;
  std::string category_label;           // the x axis's title, e.g. "difficulty"
  std::vector<std::string> categories;  // in drawing order
  std::vector<BarSeries> series;
  Axis y;                   // fixed range, or from 0 (or the smallest negative value) to the largest
  int value_decimals = -1;  // >= 0: each bar's value written above it with these decimals
  bool legend = true;
};

std::string render_svg(const BarChart& chart, Size size = {});
std::string render_svg_grid(const std::vector<BarChart>& charts, int columns, Size cell = {},
                            std::string_view title = {});
void draw(SvgDocument& svg, const BarChart& chart, double left, double top, Size size);

// ---------------------------------------------------------------------------------------------
// Colour maps with contours

// A scalar field sampled on a rectilinear grid: values[j * xs.size() + i] = f(xs[i], ys[j]).
// xs and ys are strictly increasing with at least two samples each; NaN marks a missing value
// (drawn grey, no contour through it). `render_svg`/`draw` throw std::invalid_argument
// otherwise.
struct Surface {
  std::string title;
  std::string subtitle;  // a smaller line under the title, e.g. the inputs held fixed
  Axis x;
  Axis y;
  Axis value;  // the colour bar's label, unit and optional fixed range
  std::vector<double> xs;
  std::vector<double> ys;
  std::vector<double> values;
  int contour_count = 10;              // contours at about this many nice levels; 0 = none
  std::vector<double> contour_levels;  // explicit levels (override contour_count)
};

// The value range a surface is coloured with, and its contour levels.
Range value_range(const Surface& surface);
std::vector<double> contour_levels(const Surface& surface);

struct Segment {
  double x1, y1, x2, y2;
};
// The contour line f = level as segments in data coordinates (marching squares with linear
// interpolation along cell edges; a saddle cell is resolved by its centre value).
std::vector<Segment> contour_segments(const Surface& surface, double level);

// The colour of t in [0, 1] (clamped) on a perceptually ordered dark-blue-to-yellow map,
// as "#rrggbb".
std::string colormap(double t);

std::string render_svg(const Surface& surface, Size size = {640.0, 520.0});
void draw(SvgDocument& svg, const Surface& surface, double left, double top, Size size);

}  // namespace fuzzynav::report

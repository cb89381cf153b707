// Figures for every soilbin tool, drawn by gnuplot (the Debian package gnuplot-nox) so that all
// tools draw the same way.
//
// A Figure is a column of Panels sharing the width; each Panel holds data Series (lines, steps,
// points), Bands (a filled area between two curves, e.g. +/-5 % around a running average),
// XIntervals (shaded spans of x, e.g. a steady window or a tare segment), HorizontalBands and
// HorizontalLines. A Panel may instead (or also) hold a HeatMap (a labelled grid of values, e.g.
// standardised residuals over speed x depth) or Bars (grouped categorical bars with optional
// error bars, e.g. posterior probabilities); ColorPoints colour each point by its value through
// the panel's colour scale (e.g. particles coloured by speed). Render() writes a
// self-contained gnuplot script (data in inline datablocks), runs gnuplot once per image format,
// and writes <stem>.png and/or <stem>.svg atomically; with keep_script the script is kept as
// <stem>.gp so that a figure can be restyled by hand. A missing gnuplot is an error
// (kFailedPrecondition) that says which package to install.
#ifndef SOILBIN_FIGURE_FIGURE_H_
#define SOILBIN_FIGURE_FIGURE_H_

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::figure {

enum class SeriesStyle { kLine, kStep, kPoints, kLinePoints };
const char* ToString(SeriesStyle s);  // "line", "step", "points", "linepoints".
std::optional<SeriesStyle> SeriesStyleFromString(std::string_view s);

enum class ImageFormat { kPng, kSvg };
const char* ToString(ImageFormat f);  // "png", "svg".
// Colour scales for heat maps and colour-mapped points.
enum class ColorScale {
  kDiverging,  // Blue - white - red, centred on 0 (signed quantities such as residuals).
  kSequential  // White/yellow to dark red (magnitudes such as speed or probability).
};
const char* ToString(ColorScale c);  // "diverging", "sequential".
std::optional<ColorScale> ColorScaleFromString(std::string_view s);
std::optional<ImageFormat> ImageFormatFromString(std::string_view s);

// Colours are "#rrggbb" or gnuplot colour names; "" picks the next colour of the palette.
struct Series {
  std::string label;         // Legend entry ("" for none).
  std::vector<double> x, y;  // Equal lengths; NaN in y breaks the line.
  SeriesStyle style = SeriesStyle::kLine;
  std::string color;
  double line_width = 1.5;
  double point_size = 0.5;
  bool dashed = false;
};

// Points coloured by a value through the panel's colour scale (e.g. particles by speed).
struct ColorPoints {
  std::string label;
  std::vector<double> x, y, z;  // Equal lengths; z is the colour value.
  double point_size = 0.5;
};

struct Band {
  std::string label;
  std::vector<double> x, y_low, y_high;  // Equal lengths; NaN leaves a hole.
  std::string color;
  double opacity = 0.25;
};

struct XInterval {
  double x0 = 0.0, x1 = 0.0;
  std::string label;
  std::string color = "#999999";
  double opacity = 0.15;
};

struct HorizontalBand {
  double y0 = 0.0, y1 = 0.0;
  std::string label;
  std::string color = "#999999";
  double opacity = 0.15;
};

struct HorizontalLine {
  double y = 0.0;
  std::string label;
  std::string color = "#000000";
  bool dashed = true;
};

// A grid of values drawn as coloured cells with their values written in them. Rows are
// y_labels from the bottom up, columns x_labels from the left.
struct HeatMap {
  std::vector<std::string> x_labels, y_labels;
  std::vector<double> values;  // Row-major: values[row * x_labels.size() + column]; NaN: blank.
  int decimals = 1;            // Digits of the cell labels; < 0 draws no labels.
  // Cells whose |value| reaches these get a "*" (first) or "**" (second) after the label, e.g.
  // 2 and 3 standard errors; empty for none.
  std::vector<double> marks;
};

// Grouped bars over categories: group g's bar at category c is values[c] of groups[g].
struct BarGroup {
  std::string label;
  std::vector<double> values;  // One per category; NaN: no bar.
  std::vector<double> errors;  // Empty, or one half-width per category (error bars).
  std::string color;
};
struct Bars {
  std::vector<std::string> categories;
  std::vector<BarGroup> groups;
};

struct Panel {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  std::vector<Band> bands;
  std::vector<XInterval> x_intervals;
  std::vector<HorizontalBand> y_bands;
  std::vector<HorizontalLine> y_lines;
  std::optional<std::pair<double, double>> x_range;
  std::optional<std::pair<double, double>> y_range;
  bool legend = true;
  std::string legend_position = "top right";  // gnuplot "set key" position words.
  bool grid = true;
  std::optional<HeatMap> heat_map;  // Drawn first, under any series.
  std::optional<Bars> bars;         // Categories become the x axis (0, 1, ...).
  std::vector<ColorPoints> color_points;
  // The colour scale of the heat map and the colour points; the range defaults to the data's
  // (symmetric about 0 for kDiverging).
  ColorScale color_scale = ColorScale::kSequential;
  std::optional<std::pair<double, double>> color_range;
  std::string color_label;
  bool equal_axes = false;  // One unit of x as long as one unit of y (maps, particle views).
};

struct Figure {
  std::string title;
  std::vector<Panel> panels;
  int width_px = 1000;
  int panel_height_px = 380;
  int font_size = 10;

  // Equal lengths, finite ranges, at least one panel, sizes in 100..10000 px.
  bool IsValid(std::string* error) const;
};

struct RenderOptions {
  std::vector<ImageFormat> formats = {ImageFormat::kPng, ImageFormat::kSvg};
  std::string gnuplot = "gnuplot";  // A name searched on PATH, or a path.
  bool keep_script = false;
  bool IsValid(std::string* error) const;
};

struct RenderSummary {
  std::vector<std::filesystem::path> files;  // The images (and the script when kept).
  std::string png_terminal;                  // "pngcairo" or "png".
  double seconds = 0.0;
};

// The executable for `name` (a path, or searched on PATH); the error names the package.
Result<std::filesystem::path> FindGnuplot(const std::string& name);

// The gnuplot script that draws `figure` into `output` with the given terminal.
std::string GnuplotScript(const Figure& figure, ImageFormat format,
                          const std::filesystem::path& output,
                          std::string_view png_terminal = "pngcairo");

// Renders <stem>.png / <stem>.svg (stem without extension); creates parent directories.
Result<RenderSummary> Render(const Figure& figure, const std::filesystem::path& stem,
                             const RenderOptions& options = {});

}  // namespace soilbin::figure

#endif  // SOILBIN_FIGURE_FIGURE_H_

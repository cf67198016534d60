#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

class QChart;

namespace sunfleet::plot {

/// One curve y(x); x and y in the units of the chart's axes.
struct Series {
  std::string name;  ///< legend entry
  std::vector<double> x, y;
  bool dashed = false;  ///< for references and set-points
  bool points = false;  ///< markers only, no line (scatter plots)
};

/// One panel of a figure.
struct Chart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  bool log_y = false;  ///< logarithmic y axis (base 10); every y must then be > 0
  bool log_x = false;  ///< logarithmic x axis (base 10); every x must then be > 0
};

/// Tick values of a linear axis over [lo, hi] (lo < hi): the multiples k·step inside it, of
/// a 1, 2 or 5 × 10^n step giving about five intervals (an end tick may lie outside by rounding,
/// 1e-9 of a step at most). Computed as k·step rather than by repeated addition, so the tick at
/// zero is exactly 0.
std::vector<double> ticks(double lo, double hi);
/// The label of the tick `value` on an axis whose ticks are `step` apart: `value` rounded to the
/// nearest multiple of 10^p, the largest power of ten that divides the step, and written exactly
/// with the −p decimals that step needs, so that every label of an axis has the same form and
/// none carries float noise (6.93889e-18 is "0", 0.30000000000000004 is "0.3"). Steps below
/// 10^-5 or above 10^5 are written as an integer times 10^p ("15e-6"), one exponent per axis,
/// except that a value 10^4 steps or more from zero on an axis that fine keeps the fixed form.
/// Throws std::invalid_argument for a step that is not finite and positive.
std::string tick_label(double value, double step);

/// Makes the chart's titles never cut off, whatever its size; Qt Charts elides a title that is
/// longer than the chart ("Position…") or an axis title longer than the plot ("positi…").
///  - The left axis's title is drawn by a child item of the chart in the chart's left margin,
///    which is widened to hold it: wrapped at spaces to the chart's height (the font shrunk only
///    for a word longer than that), centred on the plot as far as the chart allows.
///  - The chart's title and the bottom axis's title get a smaller font when they are wider than
///    the chart and the plot, respectively.
/// Call it once the axes are added and titled. The layout follows later resizes (a chart in a
/// QChartView) and changes to the left axis's title text, font and brush.
void keep_titles_whole(QChart& chart);
/// The object name of the child item (a QGraphicsObject) that keep_titles_whole() draws the left
/// axis's title with; its tool tip is the whole title.
inline constexpr const char* kLeftTitleName = "sunfleet::plot::left axis title";

/// Points a series is thinned to before drawing; a 20 s run at 1 kHz has 20 000.
inline constexpr std::size_t kMaxDrawnPoints = 4000;

/// `series` thinned to at most `max_points` (≥ 2) points: the samples are cut into
/// max_points / 2 consecutive buckets and each bucket keeps its minimum and its maximum, in
/// sample order, so a one-sample spike (chattering) survives. Returned unchanged when it is
/// short enough. The values must be finite (save_png checks that before it decimates). Throws
/// std::invalid_argument for max_points < 2 or mismatched x/y sizes.
Series decimate(const Series& series, std::size_t max_points = kMaxDrawnPoints);

/// Renders `charts` with Qt Charts in a grid of `columns` columns (filled row by row) and saves
/// the figure as a PNG of width × height px.
///
/// Throws std::invalid_argument, naming the chart and series, for a series whose x and y sizes
/// differ, that holds a non-finite value, or a non-positive y on a log_y chart; also for no
/// charts, columns < 1 or a non-positive size. Throws std::runtime_error naming the file when it
/// cannot be written (the parent directory is not created).
///
/// Needs a QApplication. If there is none, one is created on first use and kept for the life of
/// the process, with QT_QPA_PLATFORM=offscreen when no display is available and the variable is
/// unset, so command-line programs work headless. Qt widgets belong to the thread that created
/// the application: call this from that thread (the main thread of a GUI), or
/// std::runtime_error is thrown.
void save_png(const std::vector<Chart>& charts, const std::filesystem::path& file, int columns = 1,
              int width = 1200, int height = 800);

}  // namespace sunfleet::plot

#include "sunfleet/plot/plot.hpp"

#include <algorithm>
#include <iterator>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <Eigen/Core>
#include <QApplication>
#include <QCategoryAxis>
#include <QScatterSeries>
#include <QFile>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QImage>
#include <QImageWriter>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QPainter>
#include <QThread>
#include <QtCharts/QChart>
#include <QtCharts/QLegend>

#include "sunfleet/log/log.hpp"

namespace sunfleet::plot {
namespace {

/// A closed interval of axis values.
struct Range {
  double lo, hi;
};

Eigen::Map<const Eigen::ArrayXd> view(const std::vector<double>& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}

std::string describe(const Chart& chart, std::size_t chart_index, const Series& series,
                     std::size_t series_index) {
  return "series '" + series.name + "' (#" + std::to_string(series_index) + ") of chart '" +
         chart.title + "' (#" + std::to_string(chart_index) + ")";
}

void validate(const std::vector<Chart>& charts, int columns, int width, int height) {
  if (charts.empty()) throw std::invalid_argument("sunfleet::plot::save_png: no charts to draw");
  if (columns < 1)
    throw std::invalid_argument("sunfleet::plot::save_png: columns = " + std::to_string(columns) +
                                ", must be >= 1");
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("sunfleet::plot::save_png: image size " + std::to_string(width) +
                                "x" + std::to_string(height) + " px must be positive");
  for (std::size_t c = 0; c < charts.size(); ++c) {
    const Chart& chart = charts[c];
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      const Series& series = chart.series[s];
      const auto fail = [&](const std::string& why) {
        throw std::invalid_argument("sunfleet::plot::save_png: " + describe(chart, c, series, s) +
                                    ": " + why);
      };
      if (series.x.size() != series.y.size())
        fail(std::to_string(series.x.size()) + " x values but " + std::to_string(series.y.size()) +
             " y values");
      if (!view(series.x).allFinite()) fail("non-finite x value");
      if (!view(series.y).allFinite()) fail("non-finite y value");
      if (chart.log_y && !series.y.empty() && view(series.y).minCoeff() <= 0.0)
        fail("y value " + std::to_string(view(series.y).minCoeff()) + " <= 0 on a log_y chart");
      if (chart.log_x && !series.x.empty() && view(series.x).minCoeff() <= 0.0)
        fail("x value " + std::to_string(view(series.x).minCoeff()) + " <= 0 on a log_x chart");
    }
  }
}

/// The application Qt widgets need. One created here is leaked on purpose: destroying a
/// QApplication during static destruction, after Qt's own globals may be gone, can crash at exit.
QApplication& application() {
  if (QCoreApplication* existing = QCoreApplication::instance()) {
    auto* app = qobject_cast<QApplication*>(existing);
    if (app == nullptr)
      throw std::runtime_error(
          "sunfleet::plot::save_png needs a QApplication, but the process runs a "
          "QCoreApplication or QGuiApplication");
    return *app;
  }
  static QApplication* created = [] {
    if (!qEnvironmentVariableIsSet("DISPLAY") && !qEnvironmentVariableIsSet("WAYLAND_DISPLAY") &&
        !qEnvironmentVariableIsSet("QT_QPA_PLATFORM"))
      qputenv("QT_QPA_PLATFORM", "offscreen");
    // QApplication keeps references to argc and argv, so they must live as long as it does.
    static int argc = 1;
    static char name[] = "sunfleet";
    static char* argv[] = {name, nullptr};
    return new QApplication(argc, argv);
  }();
  return *created;
}

std::optional<Range> extent(const std::vector<Series>& series,
                            std::vector<double> Series::*values) {
  std::optional<Range> range;
  for (const Series& s : series) {
    if ((s.*values).empty()) continue;
    const auto v = view(s.*values);
    const Range r{v.minCoeff(), v.maxCoeff()};
    range = range ? Range{std::min(range->lo, r.lo), std::max(range->hi, r.hi)} : r;
  }
  return range;
}

/// `r` widened by 5 % of its span on each side; a flat range gets ±10 % of its value (±1 at 0)
/// so the curve does not sit on the frame.
///
/// A span below kMinSpan of the values' magnitude (at least 1) is rounding noise around a
/// constant — the yaw error of a yaw hold is ±1e-17 rad — and is drawn as that constant on
/// flat line: ticks a billion times finer than the values cannot be labelled.
Range padded(Range r) {
  constexpr double kMinSpan = 1e-9;
  const double magnitude = std::max({1.0, std::abs(r.lo), std::abs(r.hi)});
  if (r.hi - r.lo < kMinSpan * magnitude) {
    const double mid = std::abs(r.lo + r.hi) < kMinSpan * magnitude ? 0.0 : 0.5 * (r.lo + r.hi);
    r = {mid, mid};
  }
  const double span = r.hi - r.lo;
  const double pad = span > 0.0 ? 0.05 * span : (r.lo != 0.0 ? 0.1 * std::abs(r.lo) : 1.0);
  return {r.lo - pad, r.hi + pad};
}

/// The logarithmic counterpart of padded(), in decades; a range holding fewer than two powers
/// of ten (a flat one included) is first widened to whole decades so that two get labelled.
Range padded_log(Range r) {
  double lo = std::log10(r.lo);
  double hi = std::log10(r.hi);
  if (std::floor(hi) - std::ceil(lo) < 1.0) {
    lo = std::floor(lo);
    hi = std::max(std::ceil(hi), lo + 1.0);
  }
  const double pad = 0.05 * (hi - lo);
  return {std::pow(10.0, lo - pad), std::pow(10.0, hi + pad)};
}

/// A tick interval of 1, 2 or 5 × 10^k giving about five intervals over `span` (> 0).
double nice_step(double span) {
  const double raw = span / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return magnitude * (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0);
}

/// A linear axis over exactly `r`, labelled at ticks() with tick_label(): Qt's own dynamic
/// ticks are accumulated by addition and print the float noise at zero (6.93889e-18).
QAbstractAxis* linear_axis(Range r) {
  auto* axis = new QCategoryAxis;
  axis->setRange(r.lo, r.hi);
  axis->setStartValue(r.lo);
  axis->setLabelsPosition(QCategoryAxis::AxisLabelsPositionOnValue);
  const double step = nice_step(r.hi - r.lo);
  for (const double t : ticks(r.lo, r.hi)) axis->append(QString::fromStdString(tick_label(t, step)), t);
  return axis;
}

QAbstractAxis* log_axis(std::optional<Range> data) {
  auto* axis = new QLogValueAxis;
  const Range r = padded_log(data.value_or(Range{1.0, 10.0}));
  axis->setRange(r.lo, r.hi);
  axis->setLabelFormat("%g");
  axis->setMinorTickCount(8);
  return axis;
}

QAbstractAxis* make_y_axis(const Chart& chart) {
  const auto data = extent(chart.series, &Series::y);
  if (chart.log_y) return log_axis(data);
  return linear_axis(data ? padded(*data) : Range{0.0, 1.0});
}

QAbstractAxis* make_x_axis(const Chart& chart) {
  const auto data = extent(chart.series, &Series::x);
  if (chart.log_x) return log_axis(data);
  // Tight on the data: time axes read best from their first to their last sample.
  return linear_axis(!data ? Range{0.0, 1.0} : data->hi > data->lo ? *data : padded(*data));
}

QChart* make_chart(const Chart& spec) {
  auto* chart = new QChart;
  chart->setTitle(QString::fromStdString(spec.title));
  QFont title_font = chart->titleFont();
  title_font.setPointSizeF(11.0);
  title_font.setBold(true);
  chart->setTitleFont(title_font);
  chart->setBackgroundRoundness(0.0);
  chart->setMargins(QMargins(4, 4, 4, 4));
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->legend()->setMarkerShape(QLegend::MarkerShapeFromSeries);

  QAbstractAxis* x_axis = make_x_axis(spec);
  QAbstractAxis* y_axis = make_y_axis(spec);
  x_axis->setTitleText(QString::fromStdString(spec.x_label));
  y_axis->setTitleText(QString::fromStdString(spec.y_label));
  chart->addAxis(x_axis, Qt::AlignBottom);
  chart->addAxis(y_axis, Qt::AlignLeft);

  // Ten distinguishable colours (the theme has five, so a sixth series would repeat one),
  // by series index so that every panel of a figure colours its series alike.
  static const QColor palette[] = {QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44),
                                   QColor(214, 39, 40),  QColor(148, 103, 189), QColor(140, 86, 75),
                                   QColor(227, 119, 194), QColor(127, 127, 127), QColor(188, 189, 34),
                                   QColor(23, 190, 207)};
  std::size_t index = 0;
  for (const Series& spec_series : spec.series) {
    const QColor colour = palette[index++ % std::size(palette)];
    const Series drawn = decimate(spec_series);
    QList<QPointF> points;
    points.reserve(static_cast<qsizetype>(drawn.x.size()));
    for (std::size_t i = 0; i < drawn.x.size(); ++i) points.append(QPointF(drawn.x[i], drawn.y[i]));
    if (drawn.points) {
      auto* scatter = new QScatterSeries;
      scatter->setName(QString::fromStdString(drawn.name));
      scatter->replace(points);
      scatter->setMarkerSize(7.0);
      scatter->setPen(Qt::NoPen);
      scatter->setBrush(colour);
      chart->addSeries(scatter);
      scatter->attachAxis(x_axis);
      scatter->attachAxis(y_axis);
      continue;
    }
    auto* series = new QLineSeries;
    series->setName(QString::fromStdString(drawn.name));
    series->replace(points);
    // A line through one point draws nothing.
    series->setPointsVisible(points.size() == 1);
    chart->addSeries(series);
    series->attachAxis(x_axis);
    series->attachAxis(y_axis);
    // The theme picks the colour when the series is added, so the pen is styled afterwards.
    QPen pen = series->pen();
    pen.setColor(colour);
    pen.setWidthF(1.5);
    pen.setStyle(drawn.dashed ? Qt::DashLine : Qt::SolidLine);
    series->setPen(pen);
  }
  keep_titles_whole(*chart);
  return chart;
}

}  // namespace

std::vector<double> ticks(double lo, double hi) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument("sunfleet::plot::ticks: needs finite lo < hi, got [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  const double step = nice_step(hi - lo);
  // The tolerance keeps the end ticks of [-0.3, 0.3]: -0.3 / 0.1 is -2.9999999999999996.
  const double tolerance = 1e-9;
  std::vector<double> out;
  for (auto k = static_cast<long long>(std::ceil(lo / step - tolerance)); k * step <= hi + tolerance * step; ++k)
    out.push_back(static_cast<double>(k) * step);
  return out;
}

std::string tick_label(double value, double step) {
  if (!(step > 0.0) || !std::isfinite(step))
    throw std::invalid_argument("sunfleet::plot::tick_label: step " + std::to_string(step) +
                                " must be finite and positive");
  // p: the exponent of the largest power of ten dividing the step (−1 for 0.5 and 2.5, 2 for 500).
  // The nudge keeps a step of 1e-5 that subtraction made 9.999999999999999e-06 at p = -5.
  int p = static_cast<int>(std::floor(std::log10(step) + 1e-6));
  const auto multiple_of = [&](int e) {
    const double q = step / std::pow(10.0, e);
    return std::abs(q - std::round(q)) < 1e-6 * q;
  };
  for (int tries = 0; tries < 15 && !multiple_of(p); ++tries) --p;
  const double digits = std::round(value / std::pow(10.0, p));
  // Beyond 2^53 the integer is not exact; such a value is not a tick of an axis this fine.
  if (!(std::abs(digits) < 9e15)) return QString::number(value, 'g', 6).toStdString();
  const auto n = static_cast<long long>(digits);
  if (n == 0) return "0";
  // Far from zero in units of a fine step (2.00001 m, step 5e-6) the fixed form reads better.
  if ((p < -5 && std::abs(n) < 10000) || p > 5) return std::to_string(n) + "e" + std::to_string(p);
  std::string magnitude = std::to_string(n < 0 ? -n : n);
  if (p >= 0) {
    magnitude.append(static_cast<std::size_t>(p), '0');
  } else {
    const auto decimals = static_cast<std::size_t>(-p);
    if (magnitude.size() <= decimals) magnitude.insert(0, decimals + 1 - magnitude.size(), '0');
    magnitude.insert(magnitude.size() - decimals, ".");
  }
  return (n < 0 ? "-" : "") + magnitude;
}

Series decimate(const Series& series, std::size_t max_points) {
  if (max_points < 2)
    throw std::invalid_argument(
        "sunfleet::plot::decimate: max_points = " + std::to_string(max_points) + ", must be >= 2");
  if (series.x.size() != series.y.size())
    throw std::invalid_argument("sunfleet::plot::decimate: series '" + series.name + "' has " +
                                std::to_string(series.x.size()) + " x values but " +
                                std::to_string(series.y.size()) + " y values");
  const std::size_t n = series.y.size();
  if (n <= max_points) return series;

  const std::size_t buckets = max_points / 2;
  const auto y = view(series.y);
  Series out{series.name, {}, {}, series.dashed, series.points};
  out.x.reserve(2 * buckets);
  out.y.reserve(2 * buckets);
  const auto keep = [&](std::size_t i) {
    out.x.push_back(series.x[i]);
    out.y.push_back(series.y[i]);
  };
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t begin = b * n / buckets;
    const std::size_t end = (b + 1) * n / buckets;
    Eigen::Index lo = 0;
    Eigen::Index hi = 0;
    const auto bucket =
        y.segment(static_cast<Eigen::Index>(begin), static_cast<Eigen::Index>(end - begin));
    bucket.minCoeff(&lo);
    bucket.maxCoeff(&hi);
    keep(begin + static_cast<std::size_t>(std::min(lo, hi)));
    if (lo != hi) keep(begin + static_cast<std::size_t>(std::max(lo, hi)));
  }
  return out;
}

void save_png(const std::vector<Chart>& charts, const std::filesystem::path& file, int columns,
              int width, int height) {
  validate(charts, columns, width, height);
  QApplication& app = application();
  if (QThread::currentThread() != app.thread())
    throw std::runtime_error("sunfleet::plot::save_png('" + file.string() +
                             "') called from a thread other than the one owning the QApplication");

  const int count = static_cast<int>(charts.size());
  const int cols = std::min(columns, count);
  const int rows = (count + cols - 1) / cols;
  const double cell_width = static_cast<double>(width) / cols;
  const double cell_height = static_cast<double>(height) / rows;

  QGraphicsScene scene(0.0, 0.0, width, height);
  scene.setBackgroundBrush(Qt::white);
  for (int i = 0; i < count; ++i) {
    QChart* chart = make_chart(charts[static_cast<std::size_t>(i)]);
    scene.addItem(chart);
    // A cell smaller than Qt's minimum layout of the chart would let it spill into the next
    // cell or off the image: it is laid out at that minimum and drawn scaled down instead.
    const QSizeF minimum = chart->effectiveSizeHint(Qt::MinimumSize);
    const double scale = std::min({1.0, cell_width / minimum.width(), cell_height / minimum.height()});
    chart->setScale(scale);
    chart->setGeometry(QRectF((i % cols) * cell_width, (i / cols) * cell_height, cell_width / scale,
                              cell_height / scale));
    // Lay out axes and legend now instead of on a posted event: no event loop is needed, and a
    // GUI calling this does not get its other events dispatched from inside it.
    // keep_titles_whole() changes margins and fonts as the layout settles: a few passes.
    for (int pass = 0; pass < 4 && !chart->layout()->isActivated(); ++pass) chart->layout()->activate();
  }

  QImage image(width, height, QImage::Format_RGB32);
  image.fill(Qt::white);
  {
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.setRenderHint(QPainter::TextAntialiasing);
    scene.render(&painter, QRectF(image.rect()), scene.sceneRect());
  }

  QImageWriter writer(QFile::decodeName(file.c_str()), "png");
  if (!writer.write(image))
    throw std::runtime_error("sunfleet::plot::save_png: cannot write '" + file.string() +
                             "': " + writer.errorString().toStdString());
  log::get("plot")->debug("wrote {} ({} charts, {}x{} px)", file.string(), count, width, height);
}

}  // namespace sunfleet::plot

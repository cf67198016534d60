#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <QFontMetricsF>
#include <QGraphicsLayout>
#include <QGraphicsScene>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QString>
#include <QtCharts/QChart>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#include "sunfleet/plot/plot.hpp"

namespace {

using sunfleet::plot::Chart;
using sunfleet::plot::decimate;
using sunfleet::plot::save_png;
using sunfleet::plot::Series;

std::filesystem::path artifact(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(SUNFLEET_ARTIFACT_DIR) / "plot";
  std::filesystem::create_directories(dir);
  return dir / name;
}

QImage load(const std::filesystem::path& file) {
  QImage image(QString::fromStdString(file.string()));
  EXPECT_FALSE(image.isNull()) << file << " is not a readable image";
  return image;
}

/// Series are the only coloured things on a light-theme chart: title, labels, axes and grid are
/// shades of grey, whose channels are nearly equal.
bool coloured(QRgb p) {
  const int hi = std::max({qRed(p), qGreen(p), qBlue(p)});
  const int lo = std::min({qRed(p), qGreen(p), qBlue(p)});
  return hi - lo > 60;
}

int count_pixels(const QImage& image, const QRect& area, const std::function<bool(QRgb)>& pred) {
  int n = 0;
  for (int y = area.top(); y <= area.bottom(); ++y)
    for (int x = area.left(); x <= area.right(); ++x) n += pred(image.pixel(x, y)) ? 1 : 0;
  return n;
}

int rows_with_colour(const QImage& image) {
  int rows = 0;
  for (int y = 0; y < image.height(); ++y)
    rows += count_pixels(image, QRect(0, y, image.width(), 1), coloured) > 0 ? 1 : 0;
  return rows;
}

/// R² of a least-squares line through the topmost coloured pixel of every column that has one.
double straightness_of_curve(const QImage& image) {
  std::vector<double> xs, ys;
  for (int x = 0; x < image.width(); ++x)
    for (int y = 0; y < image.height(); ++y)
      if (coloured(image.pixel(x, y))) {
        xs.push_back(x);
        ys.push_back(y);
        break;
      }
  const double n = static_cast<double>(xs.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) mx += xs[i] / n, my += ys[i] / n;
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    sxx += (xs[i] - mx) * (xs[i] - mx);
    syy += (ys[i] - my) * (ys[i] - my);
    sxy += (xs[i] - mx) * (ys[i] - my);
  }
  return sxy * sxy / (sxx * syy);
}

Series sampled(const std::string& name, std::size_t n, double t_end,
               const std::function<double(double)>& f) {
  Series s{name, {}, {}};
  for (std::size_t i = 0; i < n; ++i) {
    const double t = t_end * static_cast<double>(i) / static_cast<double>(n - 1);
    s.x.push_back(t);
    s.y.push_back(f(t));
  }
  return s;
}

/// A 20 000-sample (20 s at 1 kHz) altitude step response with its dashed set-point.
Chart altitude_chart() {
  Series z =
      sampled("z", 20000, 20.0, [](double t) { return 1.0 - std::exp(-t) * std::cos(3.0 * t); });
  Series ref = sampled("z_ref", 20000, 20.0, [](double) { return 1.0; });
  ref.dashed = true;
  return Chart{"Altitude", "t [s]", "z [m]", {z, ref}};
}

void expect_message(const std::function<void()>& call, const std::string& needle) {
  try {
    call();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Decimate, KeepsExtremesAndOrderWithinTheLimit) {
  // Flat chattering-free signal with one single-sample spike up and one down.
  Series s = sampled("u", 20000, 20.0, [](double t) { return std::sin(t); });
  s.y[7777] = 50.0;
  s.y[12345] = -40.0;
  const Series d = decimate(s);
  std::cout << "20000 samples -> " << d.x.size() << " drawn\n";
  ASSERT_EQ(d.x.size(), d.y.size());
  EXPECT_LE(d.x.size(), sunfleet::plot::kMaxDrawnPoints);
  EXPECT_GE(d.x.size(), sunfleet::plot::kMaxDrawnPoints - 2);
  EXPECT_EQ(d.name, "u");
  EXPECT_TRUE(std::is_sorted(d.x.begin(), d.x.end()));
  EXPECT_EQ(*std::max_element(d.y.begin(), d.y.end()), 50.0);
  EXPECT_EQ(*std::min_element(d.y.begin(), d.y.end()), -40.0);
  const auto spike = std::find(d.y.begin(), d.y.end(), 50.0) - d.y.begin();
  EXPECT_EQ(d.x[static_cast<std::size_t>(spike)], s.x[7777]);
  // Every kept sample is a real sample, not an interpolation.
  for (std::size_t i = 0; i < d.x.size(); i += 97) {
    const auto j = static_cast<std::size_t>(std::lround(d.x[i] / 20.0 * 19999.0));
    EXPECT_EQ(d.y[i], s.y[j]);
  }
}

TEST(Decimate, LeavesShortSeriesAloneAndRejectsBadInput) {
  const Series s = sampled("short", 4000, 1.0, [](double t) { return t * t; });
  const Series d = decimate(s);
  EXPECT_EQ(d.x, s.x);
  EXPECT_EQ(d.y, s.y);
  EXPECT_EQ(decimate(s, 2).x.size(), 2U);
  EXPECT_THROW(decimate(s, 1), std::invalid_argument);
  expect_message([] { decimate(Series{"bent", {1, 2}, {1}}); }, "'bent'");
}

TEST(SavePng, WritesAPngOfTheRequestedSizeWithTheCurvesOnIt) {
  const auto file = artifact("altitude.png");
  save_png({altitude_chart()}, file, 1, 1000, 600);
  const QImage image = load(file);
  EXPECT_EQ(image.width(), 1000);
  EXPECT_EQ(image.height(), 600);
  const int curve = count_pixels(image, image.rect(), coloured);
  const int ink = count_pixels(image, image.rect(), [](QRgb p) { return qGray(p) < 200; });
  std::cout << "coloured pixels " << curve << ", dark pixels " << ink << "\n";
  RecordProperty("coloured_pixels", curve);
  EXPECT_GT(curve, 1000);  // two curves ~1000 px long
  EXPECT_GT(ink, 2000);    // axes, tick labels, title
  if (qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    EXPECT_EQ(QGuiApplication::platformName(),
              qEnvironmentVariable("QT_QPA_PLATFORM", "offscreen"));
  }
}

TEST(SavePng, AOneSampleSpikeInTwentyThousandStaysVisible) {
  Series flat = sampled("u", 20000, 20.0, [](double) { return 0.0; });
  const auto without = artifact("flat.png");
  save_png({Chart{"Flat", "t [s]", "u", {flat}}}, without, 1, 800, 500);
  flat.y[10001] = 1.0;
  const auto with = artifact("spike.png");
  save_png({Chart{"Spike", "t [s]", "u", {flat}}}, with, 1, 800, 500);
  const int flat_rows = rows_with_colour(load(without));
  const int spike_rows = rows_with_colour(load(with));
  std::cout << "rows with curve colour: flat " << flat_rows << ", spike " << spike_rows
            << " of 500\n";
  EXPECT_LT(flat_rows, 25);    // the line and the legend marker
  EXPECT_GT(spike_rows, 200);  // the spike spans most of the plot's height
}

TEST(SavePng, GridIsFilledRowByRow) {
  std::vector<Chart> charts;
  for (int k = 1; k <= 3; ++k) {
    const double w = k;
    charts.push_back(Chart{"sin(" + std::to_string(k) + "t)",
                           "t [s]",
                           "y",
                           {sampled("y", 2000, 10.0, [w](double t) { return std::sin(w * t); })}});
  }
  const auto three = artifact("grid_3_of_4.png");
  save_png(charts, three, 2, 1200, 800);
  const QImage image = load(three);
  ASSERT_EQ(image.size(), QSize(1200, 800));
  const auto cell = [](int col, int row) { return QRect(col * 600, row * 400, 600, 400); };
  for (const auto& [col, row] : {std::pair{0, 0}, {1, 0}, {0, 1}})
    EXPECT_GT(count_pixels(image, cell(col, row), coloured), 500) << "cell " << col << "," << row;
  EXPECT_EQ(count_pixels(image, cell(1, 1), [](QRgb p) { return p != qRgb(255, 255, 255); }), 0);

  charts.push_back(altitude_chart());
  const auto four = artifact("grid_2x2.png");
  save_png(charts, four, 2, 1200, 800);
  EXPECT_GT(count_pixels(load(four), cell(1, 1), coloured), 500);
}

TEST(SavePng, LogAxisStraightensAnExponentialDecay) {
  // Cost of a converging PSO run: 10^3 down to 10^-3, a straight line on a log axis only.
  const auto decay = [](double t) { return std::pow(10.0, 3.0 - 6.0 * t / 100.0); };
  Chart chart{"Best cost", "iteration", "J", {sampled("J", 101, 100.0, decay)}, true};
  const auto log_file = artifact("cost_log.png");
  save_png({chart}, log_file, 1, 800, 500);
  chart.log_y = false;
  const auto linear_file = artifact("cost_linear.png");
  save_png({chart}, linear_file, 1, 800, 500);
  const double r2_log = straightness_of_curve(load(log_file));
  const double r2_linear = straightness_of_curve(load(linear_file));
  std::cout << "R^2 of the drawn curve: log axis " << r2_log << ", linear axis " << r2_linear
            << "\n";
  EXPECT_GT(r2_log, 0.995);
  EXPECT_LT(r2_linear, 0.8);
}

TEST(SavePng, FlatAndEmptySeriesStillGetARange) {
  const auto file = artifact("flat_and_empty.png");
  save_png({Chart{"Hover", "t [s]", "z [m]", {sampled("z", 100, 5.0, [](double) { return 2.0; })}},
            Chart{"Nothing yet", "t [s]", "", {Series{"none", {}, {}}}},
            Chart{"Single", "t", "J", {Series{"one", {3.0}, {0.5}}}, true}},
           file, 3, 1200, 400);
  const QImage image = load(file);
  EXPECT_GT(count_pixels(image, QRect(0, 0, 400, 400), coloured), 300);
}

TEST(SavePng, RejectsBadSeriesNamingThem) {
  const auto file = artifact("never.png");
  const auto one = [&](Series s, bool log_y = false) {
    return [&file, s, log_y] {
      save_png({altitude_chart(), Chart{"Thrust", "t", "T", {s}, log_y}}, file);
    };
  };
  expect_message(one(Series{"T1", {0, 1, 2}, {1, 2}}), "series 'T1' (#0) of chart 'Thrust' (#1)");
  expect_message(one(Series{"T2", {0, 1}, {1, std::nan("")}}), "'T2'");
  expect_message(one(Series{"T3", {0, std::numeric_limits<double>::infinity()}, {1, 2}}), "'T3'");
  expect_message(one(Series{"T4", {0, 1}, {1, 0}}, true), "'T4'");
  expect_message(one(Series{"T5", {0, 1}, {1, -2}}, true), "'T5'");
  EXPECT_THROW(save_png({}, file), std::invalid_argument);
  EXPECT_THROW(save_png({altitude_chart()}, file, 0), std::invalid_argument);
  EXPECT_THROW(save_png({altitude_chart()}, file, 1, 0, 10), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(file));
}

TEST(SavePng, UnwritableFileIsNamed) {
  const std::string missing_dir = artifact("no-such-dir").string() + "/fig.png";
  expect_message([&] { save_png({altitude_chart()}, missing_dir); }, missing_dir);
  const auto dir = artifact("a-directory.png");
  std::filesystem::create_directories(dir);
  expect_message([&] { save_png({altitude_chart()}, dir); }, dir.string());
}

TEST(SavePng, RefusesAThreadThatDoesNotOwnTheApplication) {
  save_png({altitude_chart()}, artifact("main_thread.png"));  // the application now exists
  std::string error;
  std::thread worker([&] {
    try {
      save_png({altitude_chart()}, artifact("worker_thread.png"));
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  });
  worker.join();
  EXPECT_NE(error.find("thread"), std::string::npos) << error;
}

}  // namespace

TEST(Ticks, AreExactMultiplesSoZeroIsZero) {
  // -0.3 + 0.1 + 0.1 + 0.1 is 5.55e-17 by repeated addition; k·step is exactly 0.
  const std::vector<double> t = sunfleet::plot::ticks(-0.3, 0.3);
  ASSERT_FALSE(t.empty());
  EXPECT_NE(std::find(t.begin(), t.end(), 0.0), t.end());
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]);
  EXPECT_GE(t.front(), -0.3 - 1e-10);
  EXPECT_LE(t.back(), 0.3 + 1e-10);
  EXPECT_EQ(t.size(), 7U);  // both ends, although -0.3 / 0.1 is -2.9999999999999996
  EXPECT_THROW(sunfleet::plot::ticks(1.0, 1.0), std::invalid_argument);
}

TEST(Ticks, LabelsCarryNoFloatNoise) {
  using sunfleet::plot::tick_label;
  EXPECT_EQ(tick_label(6.93889e-18, 0.1), "0");
  EXPECT_EQ(tick_label(-3.47e-18, 0.05), "0");
  EXPECT_EQ(tick_label(0.1 + 0.2, 0.1), "0.3");
  EXPECT_EQ(tick_label(3 * 1e-5, 1e-5), "0.00003");
  EXPECT_EQ(tick_label(-2.5, 0.5), "-2.5");
  EXPECT_EQ(tick_label(1.0, 0.5), "1.0");
  EXPECT_EQ(tick_label(1500.0, 500.0), "1500");
  EXPECT_EQ(tick_label(7.5, 2.5), "7.5");
  EXPECT_EQ(tick_label(2.00001, 5e-6), "2.000010");
  EXPECT_THROW(tick_label(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(tick_label(1.0, std::nan("")), std::invalid_argument);
}

/// The labels save_png puts on a linear axis over [lo, hi].
std::vector<std::string> axis_labels(double lo, double hi) {
  const std::vector<double> t = sunfleet::plot::ticks(lo, hi);
  std::vector<std::string> out;
  for (const double v : t) out.push_back(sunfleet::plot::tick_label(v, t.at(1) - t.at(0)));
  return out;
}

using Labels = std::vector<std::string>;

TEST(Ticks, RangesCrossingZero) {
  EXPECT_EQ(axis_labels(-0.3, 0.3), (Labels{"-0.3", "-0.2", "-0.1", "0", "0.1", "0.2", "0.3"}));
  EXPECT_EQ(axis_labels(-1.05, 1.05), (Labels{"-1.0", "-0.5", "0", "0.5", "1.0"}));
  // errors.png's e_x: the padded range of a ±8 mm error.
  EXPECT_EQ(axis_labels(-0.0093, 0.0093), (Labels{"-0.005", "0", "0.005"}));
  EXPECT_EQ(axis_labels(-12.0, 31.0), (Labels{"-10", "0", "10", "20", "30"}));
}

TEST(Ticks, TinyRanges) {
  // e_z of the sweep, ±24 µm: the fixed form still, one form on the whole axis.
  EXPECT_EQ(axis_labels(-2.6e-5, 2.6e-5), (Labels{"-0.00002", "-0.00001", "0", "0.00001", "0.00002"}));
  EXPECT_EQ(axis_labels(-1.1e-4, 1.6e-4),
            (Labels{"-0.00010", "-0.00005", "0", "0.00005", "0.00010", "0.00015"}));
  // Below 1e-5 a step is written n·10^p with the step's exponent p.
  EXPECT_EQ(axis_labels(-2.2e-7, 2.2e-7), (Labels{"-2e-7", "-1e-7", "0", "1e-7", "2e-7"}));
  EXPECT_EQ(axis_labels(1e-7, 3e-7), (Labels{"10e-8", "15e-8", "20e-8", "25e-8", "30e-8"}));
  // A tiny span far from zero keeps its digits.
  EXPECT_EQ(axis_labels(2.000009, 2.000031), (Labels{"2.000010", "2.000015", "2.000020", "2.000025", "2.000030"}));
}

TEST(Ticks, HugeRanges) {
  EXPECT_EQ(axis_labels(0.0, 5e6), (Labels{"0", "1e6", "2e6", "3e6", "4e6", "5e6"}));
  EXPECT_EQ(axis_labels(-2e9, 3e9), (Labels{"-2e9", "-1e9", "0", "1e9", "2e9", "3e9"}));
  EXPECT_EQ(axis_labels(1.2e5, 5.1e5), (Labels{"200000", "300000", "400000", "500000"}));
  EXPECT_EQ(axis_labels(1e300, 5e300).size(), 5U);
}

TEST(Ticks, NegativeRanges) {
  EXPECT_EQ(axis_labels(-7.3, -2.1), (Labels{"-7", "-6", "-5", "-4", "-3"}));
  EXPECT_EQ(axis_labels(-0.0042, -0.0011),
            (Labels{"-0.0040", "-0.0035", "-0.0030", "-0.0025", "-0.0020", "-0.0015"}));
  EXPECT_EQ(axis_labels(-5e6, -1e6), (Labels{"-5e6", "-4e6", "-3e6", "-2e6", "-1e6"}));
}

// A channel whose error is rounding noise around zero (e_ψ of a yaw-hold) still gets a
// labelled axis, and a scatter on a log x axis draws its markers.
TEST(SavePng, TinyRangesAndScatterOnLogXAreDrawn) {
  Series noise = sampled("e_psi", 2000, 20.0, [](double t) { return 1e-17 * std::sin(7.0 * t); });
  Series cloud{"draws", {1e-4, 3e-3, 0.02, 0.5}, {460, 470, 455, 520}, false, true};
  const auto file = artifact("tiny_and_scatter.png");
  save_png({Chart{"e_ψ", "t (s)", "e_ψ (rad)", {noise}}, Chart{"Pareto", "J(e)", "J(u)", {cloud}, false, true}}, file, 2,
           1200, 500);
  const QImage image = load(file);
  EXPECT_GT(count_pixels(image, QRect(0, 0, 600, 500), coloured), 300);
  EXPECT_GT(count_pixels(image, QRect(600, 0, 600, 500), coloured), 4 * 20);
  expect_message([&] { save_png({Chart{"bad", "x", "y", {Series{"s", {0.0}, {1.0}}}, false, true}}, file); }, "log_x");
}

TEST(SavePng, RoundingNoiseAroundZeroIsDrawnFlatWithLabels) {
  // 1e-17 rad of yaw error is a flat zero; its panel must still carry tick labels (dark
  // text left of the plot area), like a panel of exact zeros.
  const auto file = artifact("noise_vs_zero.png");
  save_png({Chart{"noise", "t (s)", "e_ψ (rad)", {sampled("n", 500, 5.0, [](double t) { return 1e-17 * std::sin(t); })}},
            Chart{"zero", "t (s)", "e_ψ (rad)", {sampled("z", 500, 5.0, [](double) { return 0.0; })}}},
           file, 2, 1000, 400);
  const QImage image = load(file);
  const auto dark = [](QRgb p) { return qGray(p) < 120; };
  const int noise_labels = count_pixels(image, QRect(0, 30, 60, 300), dark);
  const int zero_labels = count_pixels(image, QRect(500, 30, 60, 300), dark);
  EXPECT_GT(noise_labels, 50);
  EXPECT_NEAR(noise_labels, zero_labels, 0.2 * zero_labels);
}

// The GUI's dock plots are about 220 × 130 px: Qt Charts alone elides titles there ("positi…").
TEST(Titles, StayWholeInsideASmallChartAndFollowItsSize) {
  save_png({altitude_chart()}, artifact("application.png"), 1, 200, 120);  // makes the QApplication
  const QString title = "Position (dashed: reference) of the selected drone";
  const QString y_title = "position of the selected drone (m)";
  QGraphicsScene scene;
  auto* chart = new QChart;
  chart->setMargins(QMargins(2, 2, 2, 2));  // as the GUI's
  chart->legend()->setAlignment(Qt::AlignBottom);
  chart->setTitle(title);
  const double nominal = chart->titleFont().pointSizeF();
  auto* x = new QValueAxis;
  auto* y = new QValueAxis;
  x->setTitleText("simulation time since the start of the flight (s)");
  y->setTitleText(y_title);
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  auto* line = new QLineSeries;
  line->setName("z");
  line->append(0.0, 0.0);
  line->append(10.0, 2.0);
  chart->addSeries(line);
  line->attachAxis(x);
  line->attachAxis(y);
  sunfleet::plot::keep_titles_whole(*chart);
  scene.addItem(chart);
  const auto resize = [&](QRectF rect) {
    chart->setGeometry(rect);
    for (int pass = 0; pass < 4 && !chart->layout()->isActivated(); ++pass) chart->layout()->activate();
  };
  const auto left_title = [&]() -> QGraphicsObject* {
    for (QGraphicsItem* item : chart->childItems())
      if (QGraphicsObject* o = item->toGraphicsObject(); o && o->objectName() == sunfleet::plot::kLeftTitleName) return o;
    return nullptr;
  };

  // Qt Charts holds a chart with a title, a legend and two titled axes at least 125 px high.
  const QRectF small(0, 0, 220, 130);
  resize(small);
  QGraphicsObject* item = left_title();
  ASSERT_NE(item, nullptr);
  const QRectF box = item->sceneBoundingRect();
  std::cout << "left title box " << box.x() << "," << box.y() << " " << box.width() << "x" << box.height()
            << ", plot area from x = " << chart->plotArea().left() << ", chart " << chart->size().width() << "x"
            << chart->size().height() << " margins " << chart->margins().left() << "," << chart->margins().top() << "\n";
  ASSERT_EQ(chart->size(), small.size());  // not held larger by its minimum size
  EXPECT_TRUE(small.contains(box));
  EXPECT_GT(box.height(), 20.0);
  EXPECT_LE(box.right(), chart->plotArea().left());
  EXPECT_EQ(item->toolTip(), y_title);
  EXPECT_FALSE(y->isTitleVisible());  // Qt's own, elided title is not drawn
  const QMargins m = chart->margins();
  EXPECT_LE(QFontMetricsF(chart->titleFont()).horizontalAdvance(title), small.width() - m.left() - m.right());
  EXPECT_LE(QFontMetricsF(x->titleFont()).horizontalAdvance(x->titleText()), chart->plotArea().width());

  QImage image(small.size().toSize(), QImage::Format_RGB32);
  image.fill(Qt::white);
  {
    QPainter painter(&image);
    scene.render(&painter, small, small);
  }
  image.save(QString::fromStdString(artifact("small_titles.png").string()));
  const int ink = count_pixels(image, box.toAlignedRect().intersected(image.rect()), [](QRgb p) { return qGray(p) < 160; });
  std::cout << "dark pixels in the left title's box: " << ink << "\n";
  EXPECT_GT(ink, 50);

  // Given room, the title is on one line again, and the chart's title at its own size.
  resize(QRectF(0, 0, 900, 500));
  const QRectF wide = left_title()->sceneBoundingRect();
  EXPECT_LT(wide.width(), box.width());
  EXPECT_GT(wide.height(), box.height());
  EXPECT_DOUBLE_EQ(chart->titleFont().pointSizeF(), nominal);
}

// A figure smaller than Qt's minimum chart layout draws each chart scaled into its cell, not
// spilling over the next one: the right cell's curve colour is only the right chart's.
TEST(SavePng, ChartsTooBigForTheirCellsAreScaledIntoThem) {
  Series left = sampled("left", 200, 10.0, [](double t) { return t; });
  const auto file = artifact("tiny_cells.png");
  save_png({Chart{"Left chart with a long title", "time since the start (s)", "position of the drone (m)", {left}},
            Chart{"Right", "t (s)", "y (m)", {}}},
           file, 2, 300, 90);
  const QImage image = load(file);
  EXPECT_GT(count_pixels(image, QRect(0, 0, 150, 90), coloured), 30);
  EXPECT_EQ(count_pixels(image, QRect(150, 0, 150, 90), coloured), 0);
}

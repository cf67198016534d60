#include <algorithm>
#include <cmath>

#include <QAbstractAxis>
#include <QFontMetricsF>
#include <QGraphicsLayout>
#include <QGraphicsObject>
#include <QPainter>
#include <QPointer>
#include <QtCharts/QChart>

#include "sunfleet/plot/plot.hpp"

namespace sunfleet::plot {
namespace {

/// Room left around a title, px: Qt pads the text it measures with a document margin, so a
/// title measured to fit exactly would still be elided.
constexpr double kSlack = 10.0;
/// Gap between the left title and the tick labels, px.
constexpr double kGap = 4.0;

/// `font` shrunk so that `text` is at most `length` px wide (unchanged if it already is).
QFont fitted(QFont font, const QString& text, double length) {
  if (!(length > 0.0)) return font;
  // Glyphs snap to whole pixels, so an advance does not scale with the point size exactly.
  for (int tries = 0; tries < 20; ++tries) {
    const double advance = QFontMetricsF(font).horizontalAdvance(text);
    if (advance <= length) break;
    const double scale = std::max(0.5, 0.98 * length / advance);
    if (font.pointSizeF() > 0.0) {
      if (font.pointSizeF() <= 1.0) break;
      font.setPointSizeF(std::max(1.0, font.pointSizeF() * scale));
    } else {
      if (font.pixelSize() <= 1) break;
      font.setPixelSize(std::max(1, static_cast<int>(std::floor(font.pixelSize() * scale))));
    }
  }
  return font;
}

/// The left axis's title, drawn rotated in the chart's left margin. Qt Charts elides a vertical
/// title to the plot's height; this one may use the chart's whole height, wraps at spaces when it
/// needs more, and sets the margin to its thickness.
class LeftTitle final : public QGraphicsObject {
 public:
  LeftTitle(QChart& chart, QAbstractAxis& axis) : QGraphicsObject(&chart), chart_(chart), axis_(&axis) {
    setObjectName(kLeftTitleName);
    base_ = chart.margins();
    axis.setTitleVisible(false);
    const auto relayout = [this] { layout(); };
    // With this item as the context, the connections end when the chart deletes it.
    connect(&chart, &QChart::geometryChanged, this, relayout);
    connect(&chart, &QChart::plotAreaChanged, this, relayout);
    connect(&axis, &QAbstractAxis::titleTextChanged, this, relayout);
    connect(&axis, &QAbstractAxis::titleFontChanged, this, relayout);
    connect(&axis, &QAbstractAxis::titleBrushChanged, this, relayout);
    connect(&axis, &QObject::destroyed, this, relayout);
    layout();
  }

  QRectF boundingRect() const override { return box_; }

  void paint(QPainter* painter, const QStyleOptionGraphicsItem*, QWidget*) override {
    if (lines_.isEmpty() || axis_ == nullptr) return;
    painter->save();
    painter->setFont(font_);
    painter->setPen(QPen(axis_->titleBrush(), 1.0));
    painter->translate(box_.center());
    painter->rotate(-90.0);
    const QRectF upright(-box_.height() / 2.0, -box_.width() / 2.0, box_.height(), box_.width());
    painter->drawText(upright, Qt::AlignCenter, lines_.join('\n'));
    painter->restore();
  }

 private:
  void layout() {
    const QString text = axis_ != nullptr ? axis_->titleText().simplified() : QString();
    const double height = chart_.size().height() - base_.top() - base_.bottom();
    if (axis_ != nullptr) font_ = axis_->titleFont();
    QStringList lines;
    double length = 0.0;
    double thickness = 0.0;
    if (!text.isEmpty() && height > 0.0) {
      const QStringList words = text.split(' ');
      const QFontMetricsF plain(font_);
      const auto widest = std::max_element(words.begin(), words.end(), [&](const QString& a, const QString& b) {
        return plain.horizontalAdvance(a) < plain.horizontalAdvance(b);
      });
      font_ = fitted(font_, *widest, height);
      const QFontMetricsF fm(font_);
      for (const QString& word : words) {
        if (!lines.isEmpty() && fm.horizontalAdvance(lines.back() + ' ' + word) <= height)
          lines.back() += ' ' + word;
        else
          lines.append(word);
      }
      for (const QString& line : lines) length = std::max(length, fm.horizontalAdvance(line));
      thickness = static_cast<double>(lines.size()) * fm.lineSpacing();
    }
    QMargins margins = base_;
    if (!lines.isEmpty()) margins.setLeft(base_.left() + static_cast<int>(std::ceil(thickness + kGap)));
    if (chart_.margins() != margins) chart_.setMargins(margins);

    // Centred on the plot, but moved as little as needed to stay inside the chart.
    const QRectF plot = chart_.plotArea();
    const double centre = plot.isValid() ? plot.center().y() : base_.top() + height / 2.0;
    const double top = std::clamp(centre - length / 2.0, static_cast<double>(base_.top()),
                                  std::max(static_cast<double>(base_.top()), base_.top() + height - length));
    prepareGeometryChange();
    lines_ = lines;
    // Where the font had to shrink, hovering over the title in the GUI shows it legibly.
    setToolTip(text);
    box_ = QRectF(base_.left(), top, thickness, length);
    update();
  }

  QChart& chart_;
  QPointer<QAbstractAxis> axis_;  ///< null once the axis is deleted: then the title goes too
  QMargins base_;
  QFont font_;
  QStringList lines_;
  QRectF box_;
};

/// Keeps `text`, drawn in `nominal` by `apply`, within `length()` px whenever the plot moves.
template <typename Length, typename Apply>
void shrink_to_fit(QChart& chart, QString text, QFont nominal, Length length, Apply apply) {
  const auto fit = [=] { apply(fitted(nominal, text, length() - kSlack)); };
  QObject::connect(&chart, &QChart::plotAreaChanged, &chart, fit);
  fit();
}

}  // namespace

void keep_titles_whole(QChart& chart) {
  QChart* c = &chart;
  if (!chart.title().isEmpty())
    // Qt lays the title out between the chart's margins, which the left title widens, and
    // truncates it a little short of them.
    shrink_to_fit(
        chart, chart.title(), chart.titleFont(),
        [c] { return c->size().width() - c->margins().left() - c->margins().right() - kSlack; },
        [c](const QFont& f) {
          if (c->titleFont() == f) return;
          // Qt truncated the title to the old font and does not lay it out again by itself.
          c->setTitleFont(f);
          c->layout()->invalidate();
        });
  bool left_done = false;
  for (QAbstractAxis* axis : chart.axes()) {
    // A second left axis would need a second margin; none of the project's charts has one.
    if (axis->alignment() == Qt::AlignLeft && !left_done) {
      new LeftTitle(chart, *axis);
      left_done = true;
    } else if (axis->alignment() == Qt::AlignBottom && !axis->titleText().isEmpty()) {
      shrink_to_fit(chart, axis->titleText(), axis->titleFont(), [c] { return c->plotArea().width(); },
                    [axis](const QFont& f) {
                      if (axis->titleFont() != f) axis->setTitleFont(f);
                    });
    }
  }
}

}  // namespace sunfleet::plot

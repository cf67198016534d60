#include "sunfleet/gui/replay_bar.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QStringList>
#include <QVBoxLayout>

#include "sunfleet/gui/style.hpp"

namespace sunfleet::gui {
namespace {

constexpr std::array kSpeeds{replay::PlaybackClock::min_speed, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0,
                             replay::PlaybackClock::max_speed};

replay::PlaybackClock::Steady::time_point now() { return replay::PlaybackClock::Steady::now(); }

QString clock(double s) {
  const int total = static_cast<int>(std::floor(std::max(s, 0.0)));
  return QString("%1:%2:%3.%4")
      .arg(total / 3600)
      .arg(total % 3600 / 60, 2, 10, QChar('0'))
      .arg(total % 60, 2, 10, QChar('0'))
      .arg(static_cast<int>((s - std::floor(s)) * 10.0));
}

}  // namespace

ReplayBar::ReplayBar(int period_ms, QWidget* parent)
    : QWidget(parent),
      clock_(0, now(), 1.0, true),
      play_(new QPushButton("Play", this)),
      speed_box_(new QComboBox(this)),
      slider_(new QSlider(Qt::Horizontal, this)),
      time_(new QLabel(this)),
      warning_(new QLabel(this)) {
  timer_.setInterval(period_ms);
  connect(&timer_, &QTimer::timeout, this, &ReplayBar::tick);
  for (const double s : kSpeeds) speed_box_->addItem(QString("%1×").arg(s), s);
  speed_box_->setCurrentIndex(3);
  connect(speed_box_, &QComboBox::currentIndexChanged, this,
          [this](int i) { clock_.set_speed(speed_box_->itemData(i).toDouble(), now()); });
  connect(play_, &QPushButton::clicked, this, [this] { playing() ? pause() : play(); });
  // The scrubber counts milliseconds from the recording's start.
  connect(slider_, &QSlider::valueChanged, this, [this](int ms) {
    if (timeline_) seek(timeline_->begin_ns() + static_cast<Nanoseconds>(ms) * 1'000'000);
  });
  time_->setMinimumWidth(170);
  warning_->setWordWrap(true);
  warning_->setTextFormat(Qt::PlainText);
  warning_->setStyleSheet(QString("color: %1; font-weight: bold;").arg(style::kWarning.name()));
  warning_->hide();
  auto* controls = new QHBoxLayout;
  controls->addWidget(play_);
  controls->addWidget(speed_box_);
  controls->addWidget(slider_, 1);
  controls->addWidget(time_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  layout->addLayout(controls);
  layout->addWidget(warning_);
  setEnabled(false);
}

void ReplayBar::open(std::unique_ptr<RecordingTimeline> timeline) {
  pause();
  timeline_ = std::move(timeline);
  const Nanoseconds length = timeline_->end_ns() - timeline_->begin_ns();
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, static_cast<int>(std::min<Nanoseconds>(length / 1'000'000, INT32_MAX)));
    slider_->setPageStep(10'000);
    slider_->setValue(0);
  }
  QStringList warnings;
  for (const std::string& w : timeline_->warnings()) warnings << "⚠ " + QString::fromStdString(w);
  warning_->setText(warnings.join('\n'));
  warning_->setVisible(!warnings.isEmpty());
  setEnabled(true);
  seek(timeline_->begin_ns());
}

void ReplayBar::close() {
  pause();
  timeline_.reset();
  setEnabled(false);
  time_->clear();
  warning_->clear();
  warning_->hide();
}

double ReplayBar::elapsed_s() const {
  return timeline_ ? static_cast<double>(t_ - timeline_->begin_ns()) * 1e-9 : 0.0;
}

void ReplayBar::seek(Nanoseconds t) {
  if (!timeline_) return;
  t_ = std::clamp(t, timeline_->begin_ns(), timeline_->end_ns());
  clock_.seek(t_, now());
  {
    const QSignalBlocker block(slider_);
    slider_->setValue(static_cast<int>((t_ - timeline_->begin_ns()) / 1'000'000));
  }
  show_time();
  emit momentChanged(t_);
}

void ReplayBar::play() {
  if (!timeline_) return;
  if (t_ >= timeline_->end_ns()) seek(timeline_->begin_ns());
  clock_.resume(now());
  timer_.start();
  play_->setText("Pause");
}

void ReplayBar::pause() {
  clock_.pause(now());
  timer_.stop();
  play_->setText("Play");
}

void ReplayBar::set_speed(double speed) {
  const double clamped = std::clamp(speed, kSpeeds.front(), kSpeeds.back());
  clock_.set_speed(clamped, now());
  const auto it = std::min_element(kSpeeds.begin(), kSpeeds.end(),
                                   [&](double a, double b) { return std::abs(a - clamped) < std::abs(b - clamped); });
  const QSignalBlocker block(speed_box_);
  speed_box_->setCurrentIndex(static_cast<int>(it - kSpeeds.begin()));
}

void ReplayBar::tick() {
  // The clock's time, not the timer's periods counted: a slow redraw must not slow the replay.
  const Nanoseconds next = clock_.position(now());
  if (next >= timeline_->end_ns()) pause();
  seek(next);
}

void ReplayBar::show_time() {
  const double length = static_cast<double>(timeline_->end_ns() - timeline_->begin_ns()) * 1e-9;
  time_->setText(clock(elapsed_s()) + " / " + clock(length));
}

}  // namespace sunfleet::gui

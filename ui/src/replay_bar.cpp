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

namespace sunfleet::gui {
namespace {

constexpr std::array kSpeeds{0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0};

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
      play_(new QPushButton("Play", this)),
      speed_box_(new QComboBox(this)),
      slider_(new QSlider(Qt::Horizontal, this)),
      time_(new QLabel(this)) {
  timer_.setInterval(period_ms);
  connect(&timer_, &QTimer::timeout, this, &ReplayBar::tick);
  for (const double s : kSpeeds) speed_box_->addItem(QString("%1×").arg(s), s);
  speed_box_->setCurrentIndex(3);
  connect(speed_box_, &QComboBox::currentIndexChanged, this,
          [this](int i) { speed_ = speed_box_->itemData(i).toDouble(); });
  connect(play_, &QPushButton::clicked, this, [this] { playing() ? pause() : play(); });
  // The scrubber counts milliseconds from the recording's start.
  connect(slider_, &QSlider::valueChanged, this, [this](int ms) {
    if (timeline_) seek(timeline_->begin_ns() + static_cast<Nanoseconds>(ms) * 1'000'000);
  });
  time_->setMinimumWidth(170);
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  layout->addWidget(play_);
  layout->addWidget(speed_box_);
  layout->addWidget(slider_, 1);
  layout->addWidget(time_);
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
  setEnabled(true);
  seek(timeline_->begin_ns());
}

void ReplayBar::close() {
  pause();
  timeline_.reset();
  setEnabled(false);
  time_->clear();
}

double ReplayBar::elapsed_s() const {
  return timeline_ ? static_cast<double>(t_ - timeline_->begin_ns()) * 1e-9 : 0.0;
}

void ReplayBar::seek(Nanoseconds t) {
  if (!timeline_) return;
  t_ = std::clamp(t, timeline_->begin_ns(), timeline_->end_ns());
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
  wall_.start();
  timer_.start();
  play_->setText("Pause");
}

void ReplayBar::pause() {
  timer_.stop();
  play_->setText("Play");
}

void ReplayBar::set_speed(double speed) {
  speed_ = std::clamp(speed, kSpeeds.front(), kSpeeds.back());
  const auto it = std::min_element(kSpeeds.begin(), kSpeeds.end(),
                                   [&](double a, double b) { return std::abs(a - speed_) < std::abs(b - speed_); });
  const QSignalBlocker block(speed_box_);
  speed_box_->setCurrentIndex(static_cast<int>(it - kSpeeds.begin()));
}

void ReplayBar::tick() {
  // Wall time actually passed, not the timer's period: a slow redraw must not slow the replay.
  const double wall_s = static_cast<double>(wall_.restart()) * 1e-3;
  const Nanoseconds next = t_ + static_cast<Nanoseconds>(wall_s * speed_ * 1e9);
  if (next >= timeline_->end_ns()) pause();
  seek(next);
}

void ReplayBar::show_time() {
  const double length = static_cast<double>(timeline_->end_ns() - timeline_->begin_ns()) * 1e-9;
  time_->setText(clock(elapsed_s()) + " / " + clock(length));
}

}  // namespace sunfleet::gui

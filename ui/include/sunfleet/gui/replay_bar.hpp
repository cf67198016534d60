#pragma once
// The timeline of a recording replayed in the window: play / pause, the speed, a scrubber that
// seeks backwards and forwards, the time, and under them the recording's warnings (reports of an
// old layout, unreachable panels it does not name) for as long as it is open. It owns the
// RecordingTimeline and the replay clock (replay::PlaybackClock, the one sunfleet-replay play runs
// on); each move of the clock is announced (momentChanged) for the window to show that moment.

#include <memory>

#include <QTimer>
#include <QWidget>

#include <sunfleet/gui/recording_timeline.hpp>
#include <sunfleet/replay/playback_clock.hpp>

class QComboBox;
class QLabel;
class QPushButton;
class QSlider;

namespace sunfleet::gui {

class ReplayBar : public QWidget {
  Q_OBJECT

 public:
  /// Advances the clock every `period_ms` while playing.
  explicit ReplayBar(int period_ms = 50, QWidget* parent = nullptr);

  /// Replays `timeline` from its start, paused.
  void open(std::unique_ptr<RecordingTimeline> timeline);
  void close();
  const RecordingTimeline* timeline() const { return timeline_.get(); }

  /// The moment shown, ns since the epoch (receive time).
  Nanoseconds time() const { return t_; }
  /// Seconds since the recording's start.
  double elapsed_s() const;
  /// Moves the clock to `t` (clamped) and announces it.
  void seek(Nanoseconds t);
  void play();
  void pause();
  bool playing() const { return timer_.isActive(); }
  /// Recording time per wall time, clamped to replay::PlaybackClock's 0.1..100.
  void set_speed(double speed);
  double speed() const { return clock_.speed(); }

  QPushButton* play_button() const { return play_; }
  QSlider* scrubber() const { return slider_; }
  QComboBox* speed_box() const { return speed_box_; }
  /// The recording's warnings (RecordingTimeline::warnings), hidden when it has none.
  QLabel* warning_label() const { return warning_; }

 signals:
  void momentChanged(qint64 t_ns);

 private:
  void tick();
  void show_time();

  std::unique_ptr<RecordingTimeline> timeline_;
  Nanoseconds t_ = 0;
  replay::PlaybackClock clock_;
  QTimer timer_;
  QPushButton* play_;
  QComboBox* speed_box_;
  QSlider* slider_;
  QLabel* time_;
  QLabel* warning_;
};

}  // namespace sunfleet::gui

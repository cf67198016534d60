#include "sunfleet/gui/camera_view.hpp"

#include <QLabel>
#include <QPainter>
#include <QTimer>
#include <QVBoxLayout>

#include <sunfleet/gui/style.hpp>

namespace sunfleet::gui {

void CameraFeed::put(const inspection::InspectedFrame& frame) {
  Frame copy{.frame_seq = frame.frame_seq, .visible = frame.visible.clone(), .detections = frame.detections, .count = 0};
  const std::lock_guard lock(mutex_);
  Frame& slot = frames_[frame.vehicle_id];
  copy.count = slot.count + 1;
  slot = std::move(copy);
}

std::optional<CameraFeed::Frame> CameraFeed::newest(const std::string& vehicle_id, std::uint64_t count_seen) const {
  const std::lock_guard lock(mutex_);
  const auto it = frames_.find(vehicle_id);
  if (it == frames_.end() || it->second.count <= count_seen) return std::nullopt;
  return it->second;
}

CameraView::CameraView(const CameraFeed& feed, int period_ms, QWidget* parent)
    : QWidget(parent), feed_(feed), caption_(new QLabel(this)), timer_(new QTimer(this)) {
  caption_->setText("<i>Select a drone: its camera frames show here while a mission is inspected.</i>");
  // Wrapped: the caption must not set the dock's width.
  caption_->setWordWrap(true);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(caption_);
  layout->addStretch(1);
  setMinimumSize(240, 180);
  timer_->setInterval(period_ms);
  connect(timer_, &QTimer::timeout, this, &CameraView::refresh);
  timer_->start();
}

void CameraView::set_vehicle(const std::string& vehicle_id) {
  if (vehicle_id == vehicle_) return;
  vehicle_ = vehicle_id;
  count_seen_ = 0;
  frame_seq_ = 0;
  boxes_ = 0;
  image_ = {};
  caption_->setText("<b>" + QString::fromStdString(vehicle_id) + "</b> — no frame yet");
  refresh();
  update();
}

void CameraView::refresh() {
  if (vehicle_.empty()) return;
  const auto frame = feed_.newest(vehicle_, count_seen_);
  if (!frame || frame->visible.empty() || frame->visible.type() != CV_8UC3) return;
  count_seen_ = frame->count;
  frame_seq_ = frame->frame_seq;
  const cv::Mat& m = frame->visible;
  image_ = QImage(m.data, m.cols, m.rows, static_cast<qsizetype>(m.step), QImage::Format_BGR888)
               .convertToFormat(QImage::Format_RGB32);
  QPainter p(&image_);
  p.setRenderHint(QPainter::Antialiasing);
  QFont font = p.font();
  font.setPixelSize(12);
  p.setFont(font);
  for (const detector::Detection& d : frame->detections) {
    const QColor colour = style::anomaly(d.anomaly_class);
    p.setPen(QPen(colour, 2.0));
    p.setBrush(Qt::NoBrush);
    const QRect box(d.box.x, d.box.y, d.box.width, d.box.height);
    p.drawRect(box.adjusted(-2, -2, 2, 2));
    const QString label = QString("%1 %2").arg(style::anomaly_name(d.anomaly_class)).arg(d.confidence, 0, 'f', 2);
    const QRect text = p.fontMetrics().boundingRect(label).adjusted(-2, 0, 2, 0);
    const QPoint at(box.left() - 2, std::max(text.height(), box.top() - 4));
    p.fillRect(text.translated(at), QColor(0, 0, 0, 160));
    p.setPen(colour);
    p.drawText(at, label);
  }
  p.end();
  boxes_ = frame->detections.size();
  caption_->setText(QString("<b>%1</b> — frame %2, %3 detection(s)")
                        .arg(QString::fromStdString(vehicle_))
                        .arg(frame_seq_)
                        .arg(boxes_));
  update();
}

void CameraView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(15, 16, 19));
  if (image_.isNull()) return;
  const QRect area = rect().adjusted(2, caption_->height() + 4, -2, -2);
  const QSize size = image_.size().scaled(area.size(), Qt::KeepAspectRatio);
  const QRect target(area.x() + (area.width() - size.width()) / 2, area.y() + (area.height() - size.height()) / 2,
                     size.width(), size.height());
  p.setRenderHint(QPainter::SmoothPixmapTransform);
  p.drawImage(target, image_);
}

}  // namespace sunfleet::gui

#include "sunfleet/inspection/frame_queue.hpp"

#include <algorithm>
#include <stdexcept>

namespace sunfleet::inspection {

FrameQueue::FrameQueue(std::size_t depth_per_vehicle) : depth_(depth_per_vehicle) {
  if (depth_ == 0) throw std::invalid_argument("frame queue: depth per vehicle must be at least 1");
}

bool FrameQueue::push(Frame frame) {
  bool dropped = false;
  {
    const std::lock_guard lock(mutex_);
    if (closed_) {
      ++dropped_[frame.vehicle_id];
      return true;
    }
    std::size_t& waiting = waiting_[frame.vehicle_id];
    if (waiting >= depth_) {
      frames_.erase(std::find_if(frames_.begin(), frames_.end(),
                                 [&](const Frame& f) { return f.vehicle_id == frame.vehicle_id; }));
      ++dropped_[frame.vehicle_id];
      --waiting;
      dropped = true;
    }
    ++waiting;
    frames_.push_back(std::move(frame));
  }
  ready_.notify_one();
  return dropped;
}

std::optional<Frame> FrameQueue::pop(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!ready_.wait_for(lock, timeout, [&] { return !frames_.empty() || closed_; })) return std::nullopt;
  if (frames_.empty()) return std::nullopt;
  Frame f = std::move(frames_.front());
  frames_.pop_front();
  --waiting_[f.vehicle_id];
  return f;
}

void FrameQueue::close() {
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

std::size_t FrameQueue::size() const {
  const std::lock_guard lock(mutex_);
  return frames_.size();
}

std::map<std::string, std::uint64_t> FrameQueue::dropped() const {
  const std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace sunfleet::inspection

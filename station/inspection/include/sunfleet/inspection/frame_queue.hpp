#pragma once
// The hand-over of camera frames from the DDS thread that receives them to the worker that
// inspects them: bounded per vehicle, newest kept. A vehicle whose frames arrive faster than they
// are inspected loses its oldest waiting ones, never another vehicle's, and the losses are counted.
// Thread-safe.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "sunfleet/inspection/frame.hpp"

namespace sunfleet::inspection {

class FrameQueue {
 public:
  /// Throws std::invalid_argument for a depth of 0.
  explicit FrameQueue(std::size_t depth_per_vehicle);

  /// Queues the frame; when its vehicle already has depth frames waiting, drops the oldest of them
  /// and returns true. A closed queue drops every frame (and returns true).
  bool push(Frame frame);
  /// The oldest waiting frame; waits up to `timeout` for one. nullopt on timeout, or when the queue
  /// is closed and empty.
  std::optional<Frame> pop(std::chrono::milliseconds timeout);
  /// Takes no more frames; pop() still hands out the waiting ones.
  void close();

  std::size_t size() const;
  /// Frames dropped so far, by vehicle.
  std::map<std::string, std::uint64_t> dropped() const;

 private:
  std::size_t depth_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Frame> frames_;
  std::map<std::string, std::size_t> waiting_;  ///< by vehicle
  std::map<std::string, std::uint64_t> dropped_;
  bool closed_ = false;
};

}  // namespace sunfleet::inspection

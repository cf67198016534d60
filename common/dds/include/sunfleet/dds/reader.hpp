#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <sunfleet/dds/types.hpp>

namespace sunfleet::dds_io {

/// Callbacks of a reader, all optional. They run on Fast DDS's listener threads, possibly before
/// the creating call returned: keep them short, make what they touch thread-safe and never destroy
/// the reader from inside one. on_sample calls come one at a time, in order; the other callbacks
/// may run concurrently with it. Exceptions they throw are logged and swallowed.
///
/// A reader with on_sample is in callback mode: every sample goes to it and Reader::take() /
/// wait() are not available. Without it, samples wait for take().
template <class T>
struct ReaderCallbacks {
  /// A sample with data.
  std::function<void(const T&, const SampleInfo&)> on_sample{};
  /// An instance stopped being alive: a writer disposed it, or its last writer lost its
  /// liveliness or went away (the "vehicle lost" signal, per vehicle). info.instance says which
  /// one, as seen in its earlier samples; reported once per transition. Fast DDS 2.9 delivers no
  /// sample for a lost writer, so that case is derived from the liveliness and match events and
  /// its source_time is the time of detection. Works in both modes, for the instances of the
  /// samples delivered or taken so far.
  std::function<void(const SampleInfo&)> on_instance_state{};
  std::function<void(const MatchEvent&)> on_matched{};
  /// A remote writer's liveliness changed: it asserted it for the first time or again, it missed
  /// its lease (the "vehicle lost" signal), or it was deleted.
  std::function<void(const LivelinessEvent&)> on_liveliness_changed{};
  /// An instance that is alive missed the topic's deadline (not reported for instances that are
  /// no longer alive, for which Fast DDS keeps firing).
  std::function<void(const DeadlineEvent&)> on_deadline_missed{};
};

namespace detail {

class ParticipantCore;

/// ReaderCallbacks with the sample type erased.
struct ReaderHooks {
  std::function<void(const void*, const SampleInfo&)> on_sample{};
  std::function<void(const SampleInfo&)> on_instance_state{};
  std::function<void(const MatchEvent&)> on_matched{};
  std::function<void(const LivelinessEvent&)> on_liveliness_changed{};
  std::function<void(const DeadlineEvent&)> on_deadline_missed{};
};

/// The type-erased reader behind Reader<T>: samples are pointers to the topic's type.
class UntypedReader {
 public:
  UntypedReader(std::shared_ptr<ParticipantCore> participant,
                std::shared_ptr<const TypeSupport> type, std::string_view topic,
                std::string_view profile, ReaderHooks hooks);
  ~UntypedReader();
  UntypedReader(UntypedReader&&) noexcept;
  UntypedReader& operator=(UntypedReader&&) noexcept;

  /// Takes the oldest sample into `data` (a default-constructed T); false when none is waiting.
  bool take_next(void* data, SampleInfo& info);
  bool wait(std::chrono::milliseconds timeout);
  int matched() const;
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;
  const std::string& topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace detail

/// Receives samples of T on one topic with the QoS of a data_reader profile, either through
/// callbacks or by polling with wait() / take(). Created by Participant::reader(); keeps its
/// participant alive. Move-only.
template <Message T>
class Reader {
 public:
  /// Takes up to `max_samples` waiting samples, oldest first, including data-less ones that
  /// report an instance that stopped being alive (info.valid_data false). Throws
  /// std::logic_error in callback mode.
  std::vector<Sample<T>> take(std::size_t max_samples = 64) {
    std::vector<Sample<T>> samples;
    for (Sample<T> next; samples.size() < max_samples; next = Sample<T>{}) {
      if (!reader_.take_next(&next.data, next.info)) break;
      samples.push_back(std::move(next));
    }
    return samples;
  }

  /// Waits until an unread sample is there; false on timeout. Throws std::logic_error in
  /// callback mode.
  bool wait(std::chrono::milliseconds timeout) { return reader_.wait(timeout); }

  /// Writers matched now.
  int matched_writers() const { return reader_.matched(); }

  /// Waits until at least `count` writers are matched; false on timeout.
  bool wait_for_writers(int count, std::chrono::milliseconds timeout) const {
    return reader_.wait_for_matched(count, timeout);
  }

  const std::string& topic() const { return reader_.topic(); }

 private:
  friend class Participant;
  explicit Reader(detail::UntypedReader reader) : reader_(std::move(reader)) {}

  static detail::ReaderHooks erase(ReaderCallbacks<T> callbacks) {
    detail::ReaderHooks hooks{
        .on_sample = {},
        .on_instance_state = std::move(callbacks.on_instance_state),
        .on_matched = std::move(callbacks.on_matched),
        .on_liveliness_changed = std::move(callbacks.on_liveliness_changed),
        .on_deadline_missed = std::move(callbacks.on_deadline_missed),
    };
    if (callbacks.on_sample) {
      hooks.on_sample = [on_sample = std::move(callbacks.on_sample)](const void* data,
                                                                     const SampleInfo& info) {
        on_sample(*static_cast<const T*>(data), info);
      };
    }
    return hooks;
  }

  detail::UntypedReader reader_;
};

}  // namespace sunfleet::dds_io

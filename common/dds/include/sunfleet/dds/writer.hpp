#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include <sunfleet/dds/types.hpp>

namespace sunfleet::dds_io {

/// Events of a writer. Called on a Fast DDS thread, possibly before the creating call returned:
/// keep them short and thread-safe; exceptions they throw are logged and swallowed.
struct WriterCallbacks {
  std::function<void(const MatchEvent&)> on_matched{};
};

namespace detail {

class ParticipantCore;

/// The type-erased writer behind Writer<T>: samples are pointers to the topic's type.
class UntypedWriter {
 public:
  UntypedWriter(std::shared_ptr<ParticipantCore> participant,
                std::shared_ptr<const TypeSupport> type, std::string_view topic,
                std::string_view profile, WriterCallbacks callbacks);
  ~UntypedWriter();
  UntypedWriter(UntypedWriter&&) noexcept;
  UntypedWriter& operator=(UntypedWriter&&) noexcept;

  void write(const void* sample);
  void dispose(const void* sample);
  int matched() const;
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;
  const std::string& topic() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace detail

/// Publishes samples of T on one topic with the QoS of a data_writer profile. Created by
/// Participant::writer(); keeps its participant alive. Move-only.
template <Message T>
class Writer {
 public:
  /// Sends a sample. Throws std::invalid_argument for a report id too long for the type (at
  /// most 255 characters; a vehicle id cannot be: its type keeps fleet::kMaxVehicleIdLength
  /// characters, so ids are checked where they come in) and std::runtime_error when Fast DDS
  /// refuses it (e.g. a reliable history that stays full).
  void write(const T& sample) { writer_.write(&sample); }

  /// Marks the instance of `sample`'s key as disposed for every reader (e.g. a vehicle leaving
  /// the fleet on purpose); only the key fields of `sample` matter.
  void dispose(const T& sample) { writer_.dispose(&sample); }

  /// Readers matched now.
  int matched_readers() const { return writer_.matched(); }

  /// Waits until at least `count` readers are matched; false on timeout.
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const {
    return writer_.wait_for_matched(count, timeout);
  }

  const std::string& topic() const { return writer_.topic(); }

 private:
  friend class Participant;
  explicit Writer(detail::UntypedWriter writer) : writer_(std::move(writer)) {}

  detail::UntypedWriter writer_;
};

}  // namespace sunfleet::dds_io

#pragma once
// Recordings made before AnomalyReport gained delta_t_c (its last member, a hot spot's ΔT): their
// report samples are 8 bytes shorter. Such a file is made as the old recorder made it: real
// reports recorded live over DDS (record_reports), then each payload cut to the old layout
// (checked by reading it as the old struct, member by member with Fast CDR, and against the size
// the old struct serializes to) and the IDL embedded without the member (rewrite_as_old). For the
// replay tests and the GUI's.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <sunfleet/dds/cdr.hpp>
#include <sunfleet/dds/participant.hpp>
#include <sunfleet/dds/topics.hpp>
#include <sunfleet/msg/idl_text.hpp>
#include <sunfleet/msg/sunfleet.h>
#include <sunfleet/recording/reader.hpp>
#include <sunfleet/recording/writer.hpp>
#include <sunfleet/replay/recorder.hpp>
#include <sunfleet/test_support.hpp>

namespace sunfleet::test {

/// The AnomalyReport of before delta_t_c, serialized as its generated code did: plain CDR after
/// the encapsulation header, its members in order.
inline std::vector<std::uint8_t> old_report_layout(const msg::AnomalyReport& r) {
  std::vector<char> buffer(4096);
  eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  cdr << r.report_id().c_str() << static_cast<std::uint32_t>(r.anomaly_class()) << r.panel_id().c_str()
      << r.position_m() << r.confidence() << r.observations() << r.vehicle_id().c_str() << r.stamp_s();
  return {buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(cdr.getSerializedDataLength())};
}

/// A payload read as the AnomalyReport of before delta_t_c, member by member as its generated
/// code did, and how many of its bytes that took; delta_t_c is left 0.
inline std::pair<msg::AnomalyReport, std::size_t> read_old_report_layout(const std::vector<std::uint8_t>& payload) {
  std::vector<char> bytes(payload.begin(), payload.end());
  eprosima::fastcdr::FastBuffer fast(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr cdr(fast, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.read_encapsulation();
  std::string id, panel, vehicle;
  std::uint32_t anomaly_class = 0, observations = 0;
  std::array<double, 3> position{};
  double confidence = 0.0, stamp_s = 0.0;
  cdr >> id >> anomaly_class >> panel >> position >> confidence >> observations >> vehicle >> stamp_s;
  msg::AnomalyReport r;
  r.report_id(id);
  r.anomaly_class(static_cast<msg::AnomalyClass>(anomaly_class));
  r.panel_id(panel);
  r.position_m(position);
  r.confidence(confidence);
  r.observations(observations);
  r.vehicle_id(vehicle);
  r.stamp_s(stamp_s);
  return {r, cdr.getSerializedDataLength()};
}

/// This build's IDL without AnomalyReport's delta_t_c: what recordings embedded before it.
inline std::string idl_before_delta_t() {
  std::string idl(msg::idl_text);
  const std::size_t member = idl.find("double delta_t_c;");
  EXPECT_NE(member, std::string::npos) << "the IDL has no AnomalyReport.delta_t_c";
  const std::size_t line = idl.rfind('\n', member) + 1;
  idl.erase(line, idl.find("};", member) - line);
  return idl;
}

/// `reports` published by a real writer on a domain of their own and recorded by the Recorder into
/// `file` with `metadata` (the Recorder adds this build's IDL).
inline void record_reports(const std::filesystem::path& file, const std::vector<msg::AnomalyReport>& reports,
                           recording::Metadata metadata) {
  using namespace std::chrono_literals;
  const int domain = random_domain();
  const std::string topic(dds_io::topic_of(std::type_identity<msg::AnomalyReport>{}).name);
  replay::Recorder recorder({.domain = domain, .file = file, .topics = {topic}, .metadata = std::move(metadata)});
  const dds_io::Participant station({.domain = domain});
  auto writer = station.writer<msg::AnomalyReport>();
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  for (const msg::AnomalyReport& r : reports) writer.write(r);
  const auto n = static_cast<std::int64_t>(reports.size());
  ASSERT_TRUE(eventually([&] { return recorder.stats().topics.at(0).samples == n; }, 10s));
  recorder.stop();
}

/// `today` rewritten into `file` as a recorder of before delta_t_c wrote it: `idl` embedded and
/// `cut` bytes off each report (8 and idl_before_delta_t(): the old layout exactly).
inline void rewrite_as_old(const std::filesystem::path& today, const std::filesystem::path& file,
                           const std::string& idl, std::size_t cut = 8) {
  const recording::Reader in(today);
  recording::Metadata m = in.metadata();
  m.idl = idl;
  m.end_ns.reset();
  recording::Writer out(file, m);
  std::map<int, int> topics;
  for (const recording::Topic& t : in.topics()) topics[t.id] = out.topic(t.name, t.type, t.key_name);
  const std::string report_type = dds_io::type_name<msg::AnomalyReport>();
  auto cursor = in.cursor();
  while (auto s = cursor.next()) {
    if (in.topic(s->topic)->type == report_type && s->kind == recording::SampleKind::data) {
      // Member by member, not byte by byte: the writer leaves alignment padding as it found it.
      msg::AnomalyReport current = dds_io::from_cdr<msg::AnomalyReport>(s->payload);
      current.delta_t_c(0.0);
      const std::vector<std::uint8_t> old(s->payload.begin(), s->payload.end() - 8);
      const auto [read, length] = read_old_report_layout(old);
      EXPECT_TRUE(read == current && length == old.size() && old.size() == old_report_layout(current).size())
          << "this build's report is not the old layout plus delta_t_c";
      s->payload.resize(s->payload.size() - cut);
    }
    s->topic = topics.at(s->topic);
    out.write(std::move(*s));
  }
  out.close();
}

}  // namespace sunfleet::test

#include <sunfleet/replay/mcap_export.hpp>

#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sunfleet/dds/raw.hpp>
#include <sunfleet/mcap/writer.hpp>
#include <sunfleet/msg/idl_text.hpp>

namespace sunfleet::replay {

McapExportStats export_mcap(const recording::Reader& recording, const std::filesystem::path& out) {
  McapExportStats stats;
  const recording::Metadata& m = recording.metadata();
  // A recording made before the IDL was embedded (or with it damaged) gets this build's.
  const std::string idl = m.idl.empty() ? std::string(msg::idl_text) : m.idl;
  mcap::Writer writer(out);
  std::map<std::string, std::uint16_t> schemas;
  std::map<int, std::uint16_t> channels;
  for (const recording::Topic& t : recording.topics()) {
    if (t.encoding != "cdr") {
      stats.problems.push_back(fmt::format("{}: topic '{}' is encoded '{}', not CDR; left out",
                                           recording.path().string(), t.name, t.encoding));
      continue;
    }
    auto [it, added] = schemas.try_emplace(t.type, 0);
    if (added) it->second = writer.add_schema(t.type, "omgidl", idl);
    channels[t.id] = writer.add_channel(it->second, t.name, "cdr", {{"key", t.key_name}});
  }
  writer.add_metadata("sunfleet.recording",
                      {{"mission_id", m.mission_id},
                       {"field_name", m.field_name},
                       {"fleet", nlohmann::json(m.fleet).dump()},
                       {"software_version", m.software_version},
                       {"domain", std::to_string(m.domain)},
                       {"start_ns", std::to_string(m.start_ns)},
                       {"end_ns", m.end_ns ? std::to_string(*m.end_ns) : std::string()}});
  if (!m.field_json.empty()) writer.add_metadata("sunfleet.field", {{"field.json", m.field_json}});
  recording::Cursor cursor = recording.cursor();
  while (auto s = cursor.next()) {
    const auto channel = channels.find(s->topic);
    if (channel == channels.end() || s->kind != recording::SampleKind::data) {
      ++stats.skipped;
      continue;
    }
    writer.write(channel->second, static_cast<std::uint32_t>(s->sequence), static_cast<std::uint64_t>(s->receive_ns),
                 static_cast<std::uint64_t>(s->source_ns), s->payload);
  }
  writer.close();
  stats.messages = writer.messages();
  for (std::string& p : recording.problems()) stats.problems.push_back(std::move(p));
  return stats;
}

}  // namespace sunfleet::replay

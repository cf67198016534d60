#include "sunfleet/cli/cli.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <vector>

#include <sunfleet/bounded_json/message.hpp>

#include "sunfleet/fleet/contract.hpp"

namespace sunfleet::cli {

namespace {

constexpr std::array<ExitCode, 13> kExitCodes{{
    {exit_code::ok, "done"},
    {exit_code::failure, "the program could not run (DDS failure, a file it could not write)"},
    {exit_code::usage, "bad arguments or a bad file (the message names it)"},
    {exit_code::not_seen, "a vehicle was not seen"},
    {exit_code::rejected, "a vehicle rejected the plan (the reason is printed)"},
    {exit_code::no_answer, "a vehicle did not answer the plan"},
    {exit_code::lost, "a vehicle was lost while it was followed"},
    {exit_code::timed_out, "a wait or a mission ran out of time"},
    {exit_code::incomplete, "a mission ended with panels not seen"},
    {exit_code::interrupted, "stopped by SIGINT or SIGTERM"},
    {exit_code::diverged, "a simulated flight diverged"},
    {exit_code::duplicate, "two live vehicles publish under one id: neither was commanded"},
    {exit_code::unreachable, "a mission saw every panel it could reach; the others were reported unreachable"},
}};

std::optional<double> number(const std::string& text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

template <class Accept>
CLI::Validator bound(std::string description, Accept accept) {
  return CLI::Validator(
      [description, accept](std::string& text) -> std::string {
        const auto v = number(text);
        if (!v) return "'" + text + "' is not a finite number";
        return accept(*v) ? std::string() : "'" + text + "' " + description;
      },
      description);
}

/// The subcommand a person was in when the parse failed: the deepest one that was parsed.
const CLI::App& deepest_parsed(const CLI::App& app) {
  const CLI::App* at = &app;
  for (auto parsed = at->get_subcommands(); !parsed.empty(); parsed = at->get_subcommands()) at = parsed.front();
  return *at;
}

std::string subcommand_names(const CLI::App& app) {
  std::string out;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (!out.empty()) out += ", ";
    out += s->get_name();
  }
  return out;
}

}  // namespace

std::span<const ExitCode> exit_codes() { return kExitCodes; }

std::string exit_codes_help() {
  std::string out = "Exit codes:\n";
  for (const ExitCode& c : kExitCodes) {
    out += (c.code < 10 ? "   " : "  ") + std::to_string(c.code) + "  " + std::string(c.meaning) + "\n";
  }
  return out;
}

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp& e) {
    app.exit(e);
    return exit_code::ok;
  } catch (const CLI::CallForAllHelp& e) {
    app.exit(e);
    return exit_code::ok;
  } catch (const CLI::ParseError& e) {
    // A mistyped subcommand is left over as a positional word; CLI11 reports only that a
    // subcommand is required or that an argument was not expected.
    const std::string program = std::filesystem::path(app.get_name()).filename().string();
    const CLI::App& at = deepest_parsed(app);
    const std::vector<std::string> left = app.remaining(true);
    const bool has_subcommands = !at.get_subcommands([](const CLI::App*) { return true; }).empty();
    if (has_subcommands && !left.empty() && !left.front().starts_with('-')) {
      std::cerr << program << ": unknown subcommand '" << left.front() << "'; one of: " << subcommand_names(at)
                << " (see " << program << " --help)\n";
      return exit_code::usage;
    }
    std::cerr << program << ": " << e.what() << " (see " << program << " --help)\n";
    return exit_code::usage;
  }
}

CLI::Validator positive() {
  return bound("must be > 0", [](double v) { return v > 0.0; });
}

CLI::Validator non_negative() {
  return bound("must be >= 0", [](double v) { return v >= 0.0; });
}

CLI::Validator between(double low, double high) {
  return bound("must be between " + bounded_json::num(low) + " and " + bounded_json::num(high),
               [low, high](double v) { return v >= low && v <= high; });
}

CLI::Validator vehicle_id() {
  return CLI::Validator([](const std::string& id) { return fleet::vehicle_id_problem(id); }, "ID");
}

}  // namespace sunfleet::cli

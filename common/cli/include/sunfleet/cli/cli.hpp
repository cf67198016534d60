#pragma once
// What every sunfleet program's command line shares, so that an exit code means the same thing
// for each of them and a mistake on the command line reads the same everywhere.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

namespace sunfleet::cli {

/// The one table of exit codes of every sunfleet program.
namespace exit_code {
constexpr int ok = 0;
constexpr int failure = 1;      ///< the program could not run (DDS, a file it could not write)
constexpr int usage = 2;        ///< bad arguments or a bad file
constexpr int not_seen = 3;     ///< a vehicle was not seen
constexpr int rejected = 4;     ///< a vehicle rejected the plan
constexpr int no_answer = 5;    ///< a vehicle did not answer the plan
constexpr int lost = 6;         ///< a vehicle was lost
constexpr int timed_out = 7;    ///< a wait or a mission ran out of time
constexpr int incomplete = 8;   ///< a mission ended with panels not seen
constexpr int interrupted = 9;  ///< SIGINT / SIGTERM
constexpr int diverged = 10;    ///< a simulated flight diverged
constexpr int duplicate = 11;   ///< two live vehicles share the id: neither was commanded
/// A mission saw every panel it could reach; the rest (under or beside a no-fly zone, out of any
/// view from outside it) were reported unreachable before and after the flight.
constexpr int unreachable = 12;
}  // namespace exit_code

struct ExitCode {
  int code;
  std::string_view meaning;
};

/// Every exit code with what it means, in ascending order.
std::span<const ExitCode> exit_codes();

/// "Exit codes:" and one line per code, for the footer of a program's --help.
std::string exit_codes_help();

/// Parses argv into `app`. Returns nothing when the program should go on; otherwise the code to
/// exit with, after printing help (0) or the error (usage). An unknown subcommand is named with
/// the valid ones: "sunfleet-station: unknown subcommand 'stauts'; one of: status, fly, ...".
std::optional<int> parse(CLI::App& app, int argc, const char* const* argv);

/// Validators whose messages say the bound in words ("must be > 0") instead of printing the
/// numeric limits of the type.
CLI::Validator positive();
CLI::Validator non_negative();
CLI::Validator between(double low, double high);
/// A vehicle id that fits the key of the topics (fleet::vehicle_id_problem()).
CLI::Validator vehicle_id();

}  // namespace sunfleet::cli

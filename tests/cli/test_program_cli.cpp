// The programs as the operator starts them: help exits 0 and lists the exit codes, a mistake on
// the command line exits 2 (usage) and a bound is said in words.
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <sunfleet/cli/cli.hpp>
#include "sunfleet/program_run.hpp"

namespace fs = std::filesystem;
namespace cli = sunfleet::cli;

namespace {

using sunfleet::test::ProgramRun;

ProgramRun run(const std::string& program, const std::vector<std::string>& args, const std::string& log_name,
               std::map<std::string, std::string> env = {}) {
  const fs::path dir = fs::path(SUNFLEET_ARTIFACT_DIR) / "program_cli";
  fs::create_directories(dir);
  return sunfleet::test::run_program(program, args, dir / (log_name + ".log"), std::move(env));
}

#ifdef SUNFLEET_WITH_GUI
constexpr bool kWithGui = true;
#else
constexpr bool kWithGui = false;
#endif

/// No display of any kind: a QApplication made here would abort.
const std::map<std::string, std::string> kNoDisplay{{"DISPLAY", ""}, {"WAYLAND_DISPLAY", ""}, {"QT_QPA_PLATFORM", "xcb"}};

}  // namespace

TEST(TuneCli, HelpListsTheExitCodes) {
  const ProgramRun help = run("sunfleet-tune", {"--help"}, "tune_help");
  EXPECT_EQ(help.code, cli::exit_code::ok) << help.output;
  EXPECT_NE(help.output.find("Exit codes:"), std::string::npos) << help.output;
  EXPECT_NE(help.output.find("10  a simulated flight diverged"), std::string::npos) << help.output;
}

TEST(TuneCli, BadArgumentsExitWithUsage) {
  const ProgramRun unknown = run("sunfleet-tune", {"--bogus"}, "tune_bogus");
  EXPECT_EQ(unknown.code, cli::exit_code::usage) << unknown.output;
  const ProgramRun range = run("sunfleet-tune", {"tune", "--alpha", "2"}, "tune_alpha");
  EXPECT_EQ(range.code, cli::exit_code::usage) << range.output;
  EXPECT_NE(range.output.find("must be between 0 and 1"), std::string::npos) << range.output;
  const ProgramRun word = run("sunfleet-tune", {"simulat"}, "tune_simulat");
  EXPECT_EQ(word.code, cli::exit_code::usage) << word.output;
  EXPECT_NE(word.output.find("unknown subcommand 'simulat'"), std::string::npos) << word.output;
}

TEST(GuiCli, HelpWorksWithoutADisplay) {
  if (!kWithGui) GTEST_SKIP() << "built without the GUI";
  const ProgramRun help = run("sunfleet-gui", {"--help"}, "gui_help", kNoDisplay);
  EXPECT_EQ(help.code, cli::exit_code::ok) << help.output;
  EXPECT_NE(help.output.find("--replay"), std::string::npos) << help.output;
  EXPECT_NE(help.output.find("Exit codes:"), std::string::npos) << help.output;
}

TEST(GuiCli, BadArgumentsExitWithUsage) {
  if (!kWithGui) GTEST_SKIP() << "built without the GUI";
  const ProgramRun unknown = run("sunfleet-gui", {"--bogus"}, "gui_bogus", kNoDisplay);
  EXPECT_EQ(unknown.code, cli::exit_code::usage) << unknown.output;
  const ProgramRun spawn = run("sunfleet-gui", {"--spawn", "99"}, "gui_spawn", kNoDisplay);
  EXPECT_EQ(spawn.code, cli::exit_code::usage) << spawn.output;
  const ProgramRun missing = run("sunfleet-gui", {"--field", "/nonexistent/field.json"}, "gui_field", kNoDisplay);
  EXPECT_EQ(missing.code, cli::exit_code::usage) << missing.output;
}

TEST(ProgramCli, EveryProgramsHelpListsTheExitCodes) {
  for (const char* program : {"sunfleet-station", "sunfleet-vehicle", "sunfleet-replay"}) {
    const ProgramRun help = run(program, {"--help"}, std::string(program) + "_help");
    EXPECT_EQ(help.code, cli::exit_code::ok) << program << "\n" << help.output;
    EXPECT_NE(help.output.find("11  two live vehicles publish under one id"), std::string::npos)
        << program << "\n" << help.output;
  }
}

TEST(ProgramCli, ABoundIsSaidInWordsNotAsTheLimitsOfADouble) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> runs{
      {"sunfleet-vehicle", {"--id", "u", "--speed", "0"}},
      {"sunfleet-station", {"mission", "--drones", "1", "--out", "unused", "--speed", "-1"}},
      {"sunfleet-station", {"spawn", "--battery-swap", "-5"}},
      {"sunfleet-replay", {"record", "--duration", "0"}}};
  for (const auto& [program, args] : runs) {
    const ProgramRun r = run(program, args, program + "_" + args[args.size() - 2].substr(2));
    EXPECT_EQ(r.code, cli::exit_code::usage) << program << "\n" << r.output;
    EXPECT_NE(r.output.find("must be >"), std::string::npos) << program << "\n" << r.output;
    EXPECT_EQ(r.output.find("179769"), std::string::npos) << program << "\n" << r.output;
  }
}

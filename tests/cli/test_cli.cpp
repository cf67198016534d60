// Every program parses its command line through sunfleet::cli: help exits 0, every mistake
// exits 2 with a message that names it, and bounds read as words, not as the type's limits.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include <sunfleet/cli/cli.hpp>

namespace cli = sunfleet::cli;

namespace {

struct Program {
  CLI::App app{"test program", "prog"};
  double speed = 1.0;
  int domain = 0;
  CLI::App* status = nullptr;
  CLI::App* field = nullptr;

  Program() {
    app.require_subcommand(1);
    app.add_option("--domain", domain)->check(cli::between(0, 232));
    status = app.add_subcommand("status", "fleet status");
    status->add_option("--speed", speed)->check(cli::positive());
    field = app.add_subcommand("field", "field files");
    field->require_subcommand(1);
    field->add_subcommand("generate", "make a field");
    field->add_subcommand("validate", "check a field");
  }

  std::optional<int> parse(std::vector<const char*> args) {
    args.insert(args.begin(), "prog");
    return cli::parse(app, static_cast<int>(args.size()), args.data());
  }
};

}  // namespace

TEST(Cli, ExitCodesAreUniqueAndTheHelpListsEachOne) {
  std::set<int> codes;
  const std::string help = cli::exit_codes_help();
  for (const cli::ExitCode& c : cli::exit_codes()) {
    EXPECT_TRUE(codes.insert(c.code).second) << "exit code " << c.code << " twice";
    EXPECT_NE(help.find(std::to_string(c.code) + "  " + std::string(c.meaning)), std::string::npos) << c.code;
  }
  EXPECT_EQ(*codes.rbegin() + 1, static_cast<int>(codes.size())) << "the codes have a gap";
}

TEST(Cli, AGoodCommandLineGoesOn) {
  Program p;
  EXPECT_FALSE(p.parse({"--domain", "7", "status", "--speed", "2.5"}).has_value());
  EXPECT_EQ(p.domain, 7);
  EXPECT_DOUBLE_EQ(p.speed, 2.5);
}

TEST(Cli, HelpExitsZero) {
  Program p;
  EXPECT_EQ(p.parse({"--help"}), cli::exit_code::ok);
}

TEST(Cli, AMistypedSubcommandIsNamedWithTheValidOnes) {
  Program p;
  testing::internal::CaptureStderr();
  EXPECT_EQ(p.parse({"--domain", "5", "stauts"}), cli::exit_code::usage);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("unknown subcommand 'stauts'"), std::string::npos) << err;
  EXPECT_NE(err.find("status, field"), std::string::npos) << err;
}

TEST(Cli, AMistypedNestedSubcommandIsNamedWithItsSiblings) {
  Program p;
  testing::internal::CaptureStderr();
  EXPECT_EQ(p.parse({"field", "generat"}), cli::exit_code::usage);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("unknown subcommand 'generat'; one of: generate, validate"), std::string::npos) << err;
}

TEST(Cli, AnUnknownOptionExitsWithUsage) {
  Program p;
  testing::internal::CaptureStderr();
  EXPECT_EQ(p.parse({"status", "--bogus"}), cli::exit_code::usage);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("--bogus"), std::string::npos);
}

TEST(Cli, BoundsAreSaidInWords) {
  for (const auto& [args, says] : std::vector<std::pair<std::vector<const char*>, std::string>>{
           {{"status", "--speed", "0"}, "'0' must be > 0"},
           {{"status", "--speed", "-3"}, "'-3' must be > 0"},
           {{"status", "--speed", "fast"}, "'fast' is not a finite number"},
           {{"status", "--speed", "inf"}, "'inf' is not a finite number"},
           {{"--domain", "300", "status"}, "'300' must be between 0 and 232"},
       }) {
    Program p;
    testing::internal::CaptureStderr();
    EXPECT_EQ(p.parse(args), cli::exit_code::usage);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find(says), std::string::npos) << err;
    EXPECT_EQ(err.find("1797"), std::string::npos) << err;
  }
}

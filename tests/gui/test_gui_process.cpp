// sunfleet-gui as the process an operator runs: SIGTERM or SIGINT while it watches the drones it
// spawned ends it with exit 0 and its drones with it, and leaves no shared-memory file of Fast
// DDS behind in /dev/shm (the GUI tests run serially, so what appears there is theirs).
#include <csignal>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <sunfleet/process/child.hpp>
#include <sunfleet/test_files.hpp>
#include <sunfleet/test_support.hpp>

#include "gui_fixture.hpp"

namespace sunfleet::gui::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class GuiProcess : public GuiTest {};

std::set<std::string> shm_files() {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator("/dev/shm")) out.insert(e.path().filename().string());
  return out;
}

/// sunfleet-vehicle processes running on `domain`.
int vehicles_on(int domain) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    std::ifstream in(e.path() / "cmdline", std::ios::binary);
    std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::string> args;
    std::istringstream split(line);
    for (std::string a; std::getline(split, a, '\0');) args.push_back(a);
    if (args.empty() || fs::path(args[0]).filename() != "sunfleet-vehicle") continue;
    for (std::size_t i = 0; i + 1 < args.size(); ++i)
      if (args[i] == "--domain" && args[i + 1] == std::to_string(domain)) ++n;
  }
  return n;
}

TEST_F(GuiProcess, EndsCleanlyOnSigtermAndSigintWithItsDronesAndNoSharedMemoryLeft) {
  for (const int signal : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(signal == SIGTERM ? "SIGTERM" : "SIGINT");
    const std::set<std::string> before = shm_files();
    const int domain = sunfleet::test::random_domain();
    const fs::path log = dir() / ("gui-" + std::to_string(signal) + ".log");
    process::Child gui(process::sibling_program("sunfleet-gui"),
                       {.args = {"--domain", std::to_string(domain), "--spawn", "2", "--field",
                                 small_field(dir(), 2, 6).string(), "--store", (dir() / "station.db").string()},
                        .env = {{"QT_QPA_PLATFORM", "offscreen"}, {"XDG_CONFIG_HOME", (dir() / "config").string()}},
                        .log_file = log});
    ASSERT_TRUE(sunfleet::test::eventually([&] { return vehicles_on(domain) == 2; }, 30s))
        << "the GUI did not start its two drones:\n" << sunfleet::test::read_all(log);
    // Long enough for the drones and the station to discover each other over shared memory.
    std::this_thread::sleep_for(3s);
    ASSERT_EQ(::kill(gui.pid(), signal), 0);
    const auto status = gui.wait_for(30s);
    ASSERT_TRUE(status) << "the GUI did not end:\n" << sunfleet::test::read_all(log);
    EXPECT_TRUE(status->success()) << status->describe() << "\n" << sunfleet::test::read_all(log);
    EXPECT_TRUE(sunfleet::test::eventually([&] { return vehicles_on(domain) == 0; }, 10s))
        << "its drones outlived it";
    std::vector<std::string> left;
    for (const std::string& f : shm_files())
      if (!before.contains(f)) left.push_back(f);
    EXPECT_TRUE(left.empty()) << left.size() << " shared-memory files left, the first " << left.front();
  }
}

}  // namespace
}  // namespace sunfleet::gui::test

// sunfleet-gui as the process an operator runs: SIGTERM or SIGINT while it watches the drones it
// spawned ends it with exit 0 and its drones with it, and leaves none of the shared-memory files
// of Fast DDS that it and its drones made behind in /dev/shm.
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

/// The files in /dev/shm now.
std::set<fs::path> shm_files() {
  std::set<fs::path> out;
  for (const auto& e : fs::directory_iterator("/dev/shm")) out.insert(e.path());
  return out;
}

/// The /dev/shm files that the processes `pids` have mapped or open. Only those of them that did
/// not exist before are checked after the exit: other test programs running beside this one make
/// and remove files there too, and a port file left by a killed process is opened again by
/// whoever takes its port next.
std::set<fs::path> shm_files_of(const std::vector<int>& pids) {
  const std::string shm = "/dev/shm/";
  std::set<fs::path> out;
  for (const int pid : pids) {
    const fs::path proc = fs::path("/proc") / std::to_string(pid);
    std::ifstream maps(proc / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(shm);
      if (at == std::string::npos) continue;
      out.insert(line.substr(at, line.find(" (deleted)", at) - at));
    }
    std::error_code ec;
    for (const auto& fd : fs::directory_iterator(proc / "fd", ec)) {
      const fs::path target = fs::read_symlink(fd.path(), ec);
      if (!ec && target.string().starts_with(shm)) out.insert(target);
    }
  }
  return out;
}

/// The sunfleet-vehicle processes running on `domain`.
std::vector<int> vehicles_on(int domain) {
  std::vector<int> pids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    std::ifstream in(e.path() / "cmdline", std::ios::binary);
    std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::string> args;
    std::istringstream split(line);
    for (std::string a; std::getline(split, a, '\0');) args.push_back(a);
    if (args.empty() || fs::path(args[0]).filename() != "sunfleet-vehicle") continue;
    for (std::size_t i = 0; i + 1 < args.size(); ++i)
      if (args[i] == "--domain" && args[i + 1] == std::to_string(domain)) pids.push_back(std::stoi(e.path().filename()));
  }
  return pids;
}

TEST_F(GuiProcess, EndsCleanlyOnSigtermAndSigintWithItsDronesAndNoSharedMemoryLeft) {
  for (const int signal : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(signal == SIGTERM ? "SIGTERM" : "SIGINT");
    const std::set<fs::path> before = shm_files();
    const int domain = sunfleet::test::random_domain();
    const fs::path log = dir() / ("gui-" + std::to_string(signal) + ".log");
    process::Child gui(process::sibling_program("sunfleet-gui"),
                       {.args = {"--domain", std::to_string(domain), "--spawn", "2", "--field",
                                 small_field(dir(), 2, 6).string(), "--store", (dir() / "station.db").string()},
                        .env = {{"QT_QPA_PLATFORM", "offscreen"}, {"XDG_CONFIG_HOME", (dir() / "config").string()}},
                        .log_file = log});
    ASSERT_TRUE(sunfleet::test::eventually([&] { return vehicles_on(domain).size() == 2; }, 30s))
        << "the GUI did not start its two drones:\n" << sunfleet::test::read_all(log);
    // Long enough for the drones and the station to discover each other over shared memory.
    std::this_thread::sleep_for(3s);
    std::vector<int> pids = vehicles_on(domain);
    pids.push_back(gui.pid());
    std::set<fs::path> held;
    for (const fs::path& f : shm_files_of(pids))
      if (!before.contains(f)) held.insert(f);
    ASSERT_FALSE(held.empty()) << "the GUI and its drones made no shared-memory file: the check would test nothing";
    ASSERT_EQ(::kill(gui.pid(), signal), 0);
    const auto status = gui.wait_for(30s);
    ASSERT_TRUE(status) << "the GUI did not end:\n" << sunfleet::test::read_all(log);
    EXPECT_TRUE(status->success()) << status->describe() << "\n" << sunfleet::test::read_all(log);
    EXPECT_TRUE(sunfleet::test::eventually([&] { return vehicles_on(domain).empty(); }, 10s))
        << "its drones outlived it";
    std::vector<fs::path> left;
    for (const fs::path& f : held)
      if (fs::exists(f)) left.push_back(f);
    EXPECT_TRUE(left.empty()) << left.size() << " of the " << held.size() << " shared-memory files they made are left, the first "
                              << left.front();
  }
}

}  // namespace
}  // namespace sunfleet::gui::test

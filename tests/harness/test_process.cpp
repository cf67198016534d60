// Child processes: exit codes, termination, and no zombie or orphan left behind.
#include <sunfleet/test_files.hpp>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include <sunfleet/process/child.hpp>

namespace {

using sunfleet::process::Child;
using sunfleet::process::ExitStatus;
using namespace std::chrono_literals;

/// Whether a process with this pid exists at all (a zombie counts: it still holds the pid).
bool exists(pid_t pid) { return ::kill(pid, 0) == 0 || errno != ESRCH; }

/// Whether it still runs: gone, or a zombie waiting for its (new) parent to reap it, is not.
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pid_field, name, state;
  // The name is in parentheses and has no spaces for the programs used here.
  return stat >> pid_field >> name >> state && state != "Z";
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "." + std::to_string(::getpid()));
}

using sunfleet::test::read_all;

TEST(Process, ExitCodeIsReported) {
  Child child("/bin/sh", {.args = {"-c", "exit 3"}});
  const auto status = child.wait_for(5s);
  ASSERT_TRUE(status);
  EXPECT_EQ(*status, (ExitStatus{ExitStatus::Kind::exited, 3}));
  EXPECT_FALSE(status->success());
  EXPECT_EQ(status->describe(), "exit code 3");
  EXPECT_FALSE(child.running());
}

TEST(Process, OutputEnvironmentAndArgumentsReachTheChild) {
  const auto log = temp_file("sunfleet_process_log");
  Child child("/bin/sh", {.args = {"-c", "echo \"$SUNFLEET_PROBE $0\"; echo oops >&2", "arg zero"},
                          .env = {{"SUNFLEET_PROBE", "probe-value"}},
                          .log_file = log});
  ASSERT_TRUE(child.wait_for(5s).value_or(ExitStatus{ExitStatus::Kind::exited, -1}).success());
  EXPECT_EQ(read_all(log), "probe-value arg zero\noops\n");
  std::filesystem::remove(log);
}

TEST(Process, NoDescriptorLeaksIntoTheChild) {
  const auto log = temp_file("sunfleet_process_fds");
  std::ofstream kept_open(temp_file("sunfleet_process_open"));  // a descriptor of this process
  Child child("/bin/sh", {.args = {"-c", "ls /proc/self/fd"}, .log_file = log});
  ASSERT_TRUE(child.wait_for(5s));
  // ls's own listing: stdin, stdout, stderr and the directory it reads.
  std::istringstream fds(read_all(log));
  int count = 0;
  for (std::string fd; fds >> fd;) ++count;
  EXPECT_LE(count, 4) << read_all(log);
  std::filesystem::remove(log);
  std::filesystem::remove(temp_file("sunfleet_process_open"));
}

TEST(Process, TerminateStopsASleepingChild) {
  Child child("/bin/sh", {.args = {"-c", "sleep 30"}});
  EXPECT_TRUE(child.running());
  EXPECT_FALSE(child.wait_for(100ms)) << "it should still sleep";
  const auto start = std::chrono::steady_clock::now();
  const ExitStatus status = child.terminate(2s);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 1s) << "SIGTERM is enough for sleep";
  EXPECT_EQ(status, (ExitStatus{ExitStatus::Kind::signaled, SIGTERM}));
  EXPECT_FALSE(exists(child.pid())) << "terminate() reaps";
}

TEST(Process, TerminateKillsAChildThatIgnoresSigterm) {
  // exec replaces the shell, so the trap's SIG_IGN is what the sleeping process has.
  Child child("/bin/sh", {.args = {"-c", "trap '' TERM; exec sleep 30"}});
  std::this_thread::sleep_for(200ms);  // let the shell install the trap
  const auto start = std::chrono::steady_clock::now();
  const ExitStatus status = child.terminate(300ms);
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(status, (ExitStatus{ExitStatus::Kind::signaled, SIGKILL}));
  EXPECT_GE(took, 300ms);
  EXPECT_LT(took, 2s);
}

TEST(Process, DestructorKillsAndReapsWithItsHelpers) {
  pid_t pid = 0;
  const auto pid_file = temp_file("sunfleet_process_grandchild");
  {
    // The shell forks a sleeping helper and waits for it: both must go.
    Child child("/bin/sh",
                {.args = {"-c", "sleep 30 & echo $! > " + pid_file.string() + "; wait"}});
    pid = child.pid();
    for (int i = 0; i < 200 && read_all(pid_file).empty(); ++i) std::this_thread::sleep_for(10ms);
  }
  const pid_t helper = std::stoi(read_all(pid_file));
  std::filesystem::remove(pid_file);
  EXPECT_FALSE(exists(pid)) << "the child is neither running nor a zombie";
  EXPECT_EQ(::waitpid(pid, nullptr, WNOHANG), -1) << "and already reaped";
  // The helper was SIGKILLed with the group; reaping it is up to whoever inherited it.
  for (int i = 0; i < 200 && alive(helper); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(alive(helper)) << "helper " << helper << " of the shell survived";
}

TEST(Process, MovedChildIsOwnedOnce) {
  Child first("/bin/sh", {.args = {"-c", "sleep 30"}});
  const pid_t pid = first.pid();
  Child second = std::move(first);
  EXPECT_EQ(second.pid(), pid);
  EXPECT_FALSE(first.running());  // NOLINT(bugprone-use-after-move): moved-from is empty
  EXPECT_EQ(second.kill(), (ExitStatus{ExitStatus::Kind::signaled, SIGKILL}));
}

TEST(Process, ProgramThatCannotStartIsNamed) {
  try {
    Child child("/nonexistent/sunfleet-vehicle");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/sunfleet-vehicle"), std::string::npos) << what;
    EXPECT_NE(what.find("No such file"), std::string::npos) << what;
  }
  try {
    Child child("/bin/sh", {.log_file = "/nonexistent/dir/child.log"});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/child.log"), std::string::npos)
        << e.what();
  }
}

TEST(Process, SiblingProgramIsNextToThisExecutable) {
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  EXPECT_EQ(sunfleet::process::sibling_program(self.filename().string()), self);
  EXPECT_THROW(sunfleet::process::sibling_program("no-such-program"), std::runtime_error);
}

}  // namespace

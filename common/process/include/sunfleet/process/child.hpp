#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sunfleet::process {

/// How a child process ended.
struct ExitStatus {
  enum class Kind { exited, signaled };
  Kind kind = Kind::exited;
  /// The exit code for Kind::exited, the signal number for Kind::signaled; exit code -1 when the
  /// status was collected by someone else (SIGCHLD ignored) and is unknown.
  int value = 0;

  bool success() const { return kind == Kind::exited && value == 0; }
  /// "exit code 3", "signal 9 (Killed)".
  std::string describe() const;
  bool operator==(const ExitStatus&) const = default;
};

struct SpawnOptions {
  /// Arguments after the program name (argv[1..]).
  std::vector<std::string> args{};
  /// Variables set in the child on top of this process's environment (a name here replaces
  /// the inherited value).
  std::map<std::string, std::string> env{};
  /// Receives the child's stdout and stderr, truncated first; empty: the child shares this
  /// process's stdout and stderr. The child's stdin is always /dev/null.
  std::filesystem::path log_file{};
};

/// One child process, owned: the destructor SIGKILLs whatever still runs and reaps it, so that no
/// orphan or zombie survives the owner, also when a test fails half-way. The child leads its own
/// process group and every signal goes to that group, so helpers it forked (a shell's commands)
/// die with it. When the thread that spawned it dies without cleaning up (a crash, a SIGKILL from
/// ctest's timeout), the kernel SIGKILLs the child (PR_SET_PDEATHSIG). Move-only.
class Child {
 public:
  /// Starts `program` (a path; no PATH search). Every descriptor of this process except the
  /// standard three is closed in the child. Throws std::runtime_error naming the program when it
  /// cannot be started (missing, not executable, ...) and naming the log file when that cannot
  /// be created.
  Child(const std::filesystem::path& program, SpawnOptions options = {});
  ~Child();
  Child(Child&& other) noexcept;
  Child& operator=(Child&& other) noexcept;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  /// The child's pid, still valid (and reserved for it) after it ended until it is reaped.
  pid_t pid() const { return pid_; }
  const std::filesystem::path& program() const { return program_; }

  /// True until the child has ended; reaps it when it has.
  bool running();
  /// The exit status once the child has ended, else std::nullopt after `timeout`.
  std::optional<ExitStatus> wait_for(std::chrono::milliseconds timeout);
  /// Asks the child to stop with SIGTERM, waits up to `grace`, then SIGKILLs it; returns how it
  /// ended (immediately when it had already ended).
  ExitStatus terminate(std::chrono::milliseconds grace = std::chrono::seconds(2));
  /// SIGKILLs the child now and reaps it.
  ExitStatus kill();

 private:
  void signal_group(int signal) const;
  ExitStatus reap_blocking();

  std::filesystem::path program_;
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_{};
};

/// `name` in the directory of the running executable, where the build and the install put every
/// program of sunfleet (tests and the station run from build/bin next to sunfleet-vehicle).
/// Throws std::runtime_error naming the path when no such program is there.
std::filesystem::path sibling_program(std::string_view name);

}  // namespace sunfleet::process

#include "sunfleet/process/child.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <utility>

#include <sunfleet/install/paths.hpp>

extern char** environ;

namespace sunfleet::process {
namespace {

std::string error_text(int error) { return std::strerror(error); }

/// What a child reaped by someone else (SIGCHLD ignored) reports: its real status is gone.
constexpr ExitStatus unknown_status{ExitStatus::Kind::exited, -1};

ExitStatus decode(int raw) {
  if (WIFSIGNALED(raw)) return {ExitStatus::Kind::signaled, WTERMSIG(raw)};
  return {ExitStatus::Kind::exited, WEXITSTATUS(raw)};
}

/// This process's environment with `additions` replacing or adding variables, as NAME=value.
std::vector<std::string> merged_environment(const std::map<std::string, std::string>& additions) {
  std::vector<std::string> env;
  for (char** entry = environ; entry && *entry; ++entry) {
    const std::string_view text(*entry);
    const auto name = text.substr(0, text.find('='));
    if (!additions.contains(std::string(name))) env.emplace_back(text);
  }
  for (const auto& [name, value] : additions) env.push_back(name + "=" + value);
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (auto& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

/// A file descriptor closed when it goes out of scope.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

/// Runs in the forked child, where only async-signal-safe calls are allowed; never returns.
[[noreturn]] void exec_child(const char* program, char* const* argv, char* const* envp,
                             pid_t parent, int stdin_fd, int log_fd, int error_fd) {
  ::setpgid(0, 0);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  // The parent may have died before prctl took effect; then nobody would ever reap us.
  if (::getppid() != parent) ::_exit(127);

  sigset_t none;
  ::sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  struct sigaction defaults {};
  defaults.sa_handler = SIG_DFL;
  for (int sig = 1; sig < NSIG; ++sig) ::sigaction(sig, &defaults, nullptr);

  ::dup2(stdin_fd, STDIN_FILENO);
  if (log_fd >= 0) {
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
  }
  // Nothing of this process (sockets, shared-memory segments of Fast DDS) may leak into the
  // child; the error pipe is close-on-exec and goes away with a successful exec.
  if (error_fd > 3) ::close_range(3, static_cast<unsigned>(error_fd - 1), 0);
  ::close_range(static_cast<unsigned>(error_fd + 1), ~0U, 0);

  ::execve(program, argv, envp);
  const int error = errno;
  [[maybe_unused]] const auto written = ::write(error_fd, &error, sizeof error);
  ::_exit(127);
}

}  // namespace

std::string ExitStatus::describe() const {
  if (kind == Kind::exited) return "exit code " + std::to_string(value);
  const char* name = ::strsignal(value);
  return "signal " + std::to_string(value) + " (" + (name ? name : "unknown") + ")";
}

Child::Child(const std::filesystem::path& program, SpawnOptions options) : program_(program) {
  std::vector<std::string> argv_text{program.string()};
  argv_text.insert(argv_text.end(), options.args.begin(), options.args.end());
  std::vector<std::string> env_text = merged_environment(options.env);
  const auto argv = pointers(argv_text);
  const auto envp = pointers(env_text);

  const Fd stdin_fd(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  if (stdin_fd.get() < 0) throw std::runtime_error("cannot open /dev/null: " + error_text(errno));
  const bool logged = !options.log_file.empty();
  const Fd log_fd(
      logged ? ::open(options.log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)
             : -1);
  if (logged && log_fd.get() < 0) {
    throw std::runtime_error("cannot create the log file " + options.log_file.string() + " for " +
                             program.string() + ": " + error_text(errno));
  }
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    throw std::runtime_error("cannot start " + program.string() + ": pipe: " + error_text(errno));
  }
  Fd error_read(pipe_fds[0]);
  Fd error_write(pipe_fds[1]);

  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0)
    throw std::runtime_error("cannot start " + program.string() + ": fork: " + error_text(errno));
  if (pid == 0) {
    exec_child(argv_text.front().c_str(), argv.data(), envp.data(), parent, stdin_fd.get(),
               log_fd.get(), error_write.get());
  }
  // Also here, so that the group exists before the first signal whichever process runs first.
  ::setpgid(pid, pid);
  pid_ = pid;
  error_write.reset();

  int exec_error = 0;
  ssize_t got = 0;
  do {
    got = ::read(error_read.get(), &exec_error, sizeof exec_error);
  } while (got < 0 && errno == EINTR);
  if (got > 0) {
    reap_blocking();
    pid_ = -1;
    throw std::runtime_error("cannot start " + program.string() + ": " + error_text(exec_error));
  }
}

Child::~Child() {
  if (pid_ > 0 && !status_) kill();
}

Child::Child(Child&& other) noexcept
    : program_(std::move(other.program_)),
      pid_(std::exchange(other.pid_, -1)),
      status_(std::exchange(other.status_, std::nullopt)) {}

Child& Child::operator=(Child&& other) noexcept {
  if (this != &other) {
    if (pid_ > 0 && !status_) kill();
    program_ = std::move(other.program_);
    pid_ = std::exchange(other.pid_, -1);
    status_ = std::exchange(other.status_, std::nullopt);
  }
  return *this;
}

bool Child::running() {
  if (pid_ <= 0 || status_) return false;
  int raw = 0;
  const pid_t r = ::waitpid(pid_, &raw, WNOHANG);
  if (r == pid_) {
    status_ = decode(raw);
    return false;
  }
  if (r < 0 && errno == ECHILD) {
    status_ = unknown_status;
    return false;
  }
  return true;
}

std::optional<ExitStatus> Child::wait_for(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  // A short poll: waitpid has no timeout, and a few ms of latency is nothing for process ends.
  while (running()) {
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return status_;
}

ExitStatus Child::terminate(std::chrono::milliseconds grace) {
  if (!running()) return status_.value_or(ExitStatus{});
  signal_group(SIGTERM);
  if (const auto status = wait_for(grace)) return *status;
  return kill();
}

ExitStatus Child::kill() {
  if (!running()) return status_.value_or(ExitStatus{});
  signal_group(SIGKILL);
  return reap_blocking();
}

void Child::signal_group(int signal) const {
  // The unreaped leader keeps the group id reserved, so this cannot hit a stranger.
  if (::kill(-pid_, signal) != 0) ::kill(pid_, signal);
}

ExitStatus Child::reap_blocking() {
  int raw = 0;
  pid_t r = 0;
  do {
    r = ::waitpid(pid_, &raw, 0);
  } while (r < 0 && errno == EINTR);
  status_ = r == pid_ ? decode(raw) : unknown_status;
  return *status_;
}

std::filesystem::path sibling_program(std::string_view name) {
  const auto self = install::running_program();
  auto path = self.parent_path() / name;
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error(path.string() + ": program not found next to " + self.string());
  }
  return path;
}

}  // namespace sunfleet::process

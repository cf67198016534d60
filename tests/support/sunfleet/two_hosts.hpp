#pragma once
// Two hosts on one machine, for the tests of a fleet across hosts: two network namespaces, A and
// B, joined by a veth pair, nothing else in them but their loopback. Nothing here touches the
// machine's own interfaces, and the destructor deletes both namespaces (the link goes with them).
// Needs root (CAP_SYS_ADMIN and CAP_NET_ADMIN).

#include <unistd.h>

#include <array>
#include <chrono>
#include <exception>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <sunfleet/process/child.hpp>

#include "sunfleet/program_run.hpp"
#include "sunfleet/test_files.hpp"

namespace sunfleet::test {

/// Runs `ip` with `args`; true when it succeeds.
inline bool ip(const std::vector<std::string>& args) {
  process::Child child("/usr/sbin/ip", {.args = args, .env = {}, .log_file = {}});
  const auto status = child.wait_for(std::chrono::seconds(10));
  return status && status->success();
}

class TwoHosts {
 public:
  enum class Host { a, b };
  struct Options {
    std::string tag;            ///< a letter or two naming the test in the namespace and link names
    std::string subnet;         ///< the link's /24 without its last byte ("10.77.0"): A is .1, B is .2
    bool multicast = true;      ///< multicast on, routed over the link; off, discovery has to be unicast
    std::filesystem::path logs; ///< where the programs started in a host write their output
  };

  explicit TwoHosts(Options options) : options_(std::move(options)) {
    const std::string pid = std::to_string(::getpid());
    ns_ = {"sf-" + options_.tag + "-a-" + pid, "sf-" + options_.tag + "-b-" + pid};
    // Interface names have at most 15 characters.
    link_ = {options_.tag + "a" + pid, options_.tag + "b" + pid};
  }
  ~TwoHosts() {
    for (int i = 0; i < made_; ++i) ip({"netns", "del", ns_[i]});
  }
  TwoHosts(const TwoHosts&) = delete;
  TwoHosts& operator=(const TwoHosts&) = delete;

  /// Makes both namespaces and the link. False when this process may not make a namespace (not
  /// root): the caller skips. Throws std::runtime_error naming the step that failed otherwise.
  bool make() {
    if (::geteuid() != 0 || !ip({"netns", "add", ns_[0]})) return false;
    made_ = 1;
    must({"netns", "add", ns_[1]});
    made_ = 2;
    must({"link", "add", link_[0], "netns", ns_[0], "type", "veth", "peer", "name", link_[1], "netns", ns_[1]});
    for (const Host h : {Host::a, Host::b}) {
      must({"-n", ns(h), "link", "set", "lo", "up"});
      must({"-n", ns(h), "addr", "add", address(h) + "/24", "dev", link(h)});
      must({"-n", ns(h), "link", "set", link(h), "up", "multicast", options_.multicast ? "on" : "off"});
      if (options_.multicast) must({"-n", ns(h), "route", "add", "224.0.0.0/4", "dev", link(h)});
    }
    return true;
  }

  const std::string& ns(Host h) const { return ns_[index(h)]; }
  /// The host's end of the veth pair.
  const std::string& link(Host h) const { return link_[index(h)]; }
  std::string address(Host h) const { return options_.subnet + (h == Host::a ? ".1" : ".2"); }
  const std::filesystem::path& logs() const { return options_.logs; }

  /// `program` with `args` started in host `h`, its output into logs()/`log`, with `env` on top of
  /// this process's environment.
  process::Child start(Host h, const std::string& program, std::vector<std::string> args, const std::string& log,
                       std::map<std::string, std::string> env = {}) const {
    args.insert(args.begin(), {"netns", "exec", ns(h), program});
    return process::Child("/usr/sbin/ip", {.args = args, .env = std::move(env), .log_file = options_.logs / log});
  }

  /// `program` with `args` run to its end in host `h` (at most `timeout`).
  ProgramRun run(Host h, const std::string& program, std::vector<std::string> args, const std::string& log,
                 std::chrono::seconds timeout = std::chrono::seconds(10)) const {
    process::Child child = start(h, program, std::move(args), log);
    const auto status = child.wait_for(timeout);
    return {status ? status->value : -1, read_all(options_.logs / log)};
  }

  /// Packets host `h`'s end of the link has received; -1 when it could not be read.
  long received(Host h) const { return link_statistic(h, "rx_packets"); }
  /// Bytes host `h`'s end of the link has received; -1 when it could not be read.
  long received_bytes(Host h) const { return link_statistic(h, "rx_bytes"); }

 private:
  static std::size_t index(Host h) { return h == Host::a ? 0 : 1; }
  static void must(const std::vector<std::string>& args) {
    if (!ip(args)) {
      std::string command = "ip";
      for (const std::string& a : args) command += " " + a;
      throw std::runtime_error("two hosts: `" + command + "` failed");
    }
  }
  /// A counter of /sys/class/net/LINK/statistics, read from inside the host (sysfs shows the
  /// interfaces of the reader's namespace).
  long link_statistic(Host h, const std::string& name) const {
    const ProgramRun cat =
        run(h, "/bin/cat", {"/sys/class/net/" + link(h) + "/statistics/" + name}, link(h) + "_" + name + ".txt");
    try {
      return cat.code == 0 ? std::stol(cat.output) : -1;
    } catch (const std::exception&) {
      return -1;
    }
  }

  Options options_;
  std::array<std::string, 2> ns_, link_;
  int made_ = 0;
};

}  // namespace sunfleet::test

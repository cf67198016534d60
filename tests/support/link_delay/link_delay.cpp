// link_delay: a slow, dark-now-and-then link for the tests, made of a netfilter queue because this
// kernel has no netem. iptables rules send a namespace's packets to NFQUEUE number --queue; this
// program, run inside that namespace, holds each packet for --delay-ms and then lets it go
// (ACCEPT), in arrival order. With --blackout-every-ms it drops instead every packet whose time
// comes while the link is dark (--blackout-ms long, the first --first-blackout-ms after the start).
// At most --capacity packets are held; one more is dropped. It ends by itself after --lifetime-s,
// or on SIGINT/SIGTERM, and then prints what it did.
//
// Output: "ready" once the queue is bound, "blackout N at T s" as each begins, and a last line
// "passed P dropped_dark D dropped_full F blackouts B".
#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <sys/socket.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include <sunfleet/process/stop_signal.hpp>

#include "delay_line.hpp"

namespace {

using namespace std::chrono;
namespace ld = sunfleet::link_delay;

struct Counts {
  long passed = 0;
  long dropped_dark = 0;
  long dropped_full = 0;
};

struct Queue {
  nfq_q_handle* handle = nullptr;
  ld::DelayLine* line = nullptr;
  Counts* counts = nullptr;
};

int on_packet(nfq_q_handle* handle, nfgenmsg*, nfq_data* data, void* context) {
  auto& q = *static_cast<Queue*>(context);
  const nfqnl_msg_packet_hdr* header = nfq_get_msg_packet_hdr(data);
  if (header == nullptr) return 0;
  const std::uint32_t id = ntohl(header->packet_id);
  if (!q.line->push(id, ld::Clock::now())) {
    ++q.counts->dropped_full;
    return nfq_set_verdict(handle, id, NF_DROP, 0, nullptr);
  }
  return 0;
}

void fail(const char* what) {
  std::cerr << "link_delay: " << what << ": " << std::strerror(errno) << std::endl;
  std::exit(1);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Delays (and blacks out) the packets of a netfilter queue");
  int queue = 0;
  long delay_ms = 100;
  std::size_t capacity = 10000;
  double lifetime_s = 300.0;
  long first_blackout_ms = 0, blackout_every_ms = 0, blackout_ms = 0;
  app.add_option("--queue", queue, "NFQUEUE number")->check(CLI::Range(0, 65535));
  app.add_option("--delay-ms", delay_ms, "how long each packet is held")->check(CLI::NonNegativeNumber);
  app.add_option("--capacity", capacity, "packets held at most")->check(CLI::PositiveNumber);
  app.add_option("--lifetime-s", lifetime_s, "seconds after which it ends by itself")->check(CLI::PositiveNumber);
  app.add_option("--first-blackout-ms", first_blackout_ms, "when the first blackout begins")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--blackout-every-ms", blackout_every_ms, "period of the blackouts (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--blackout-ms", blackout_ms, "length of each blackout")->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (blackout_every_ms > 0 && blackout_ms >= blackout_every_ms) {
    std::cerr << "link_delay: --blackout-ms must be shorter than --blackout-every-ms\n";
    return 2;
  }
  const ld::Blackouts blackouts{milliseconds(first_blackout_ms), milliseconds(blackout_every_ms),
                                milliseconds(blackout_ms)};
  ld::DelayLine line(milliseconds(delay_ms), capacity);
  Counts counts;
  sunfleet::process::catch_stop_signals();

  nfq_handle* nfq = nfq_open();
  if (nfq == nullptr) fail("nfq_open");
  Queue q{.handle = nullptr, .line = &line, .counts = &counts};
  q.handle = nfq_create_queue(nfq, static_cast<std::uint16_t>(queue), on_packet, &q);
  if (q.handle == nullptr) fail("nfq_create_queue (is another program bound to the queue?)");
  // Only the packet's id is needed for a verdict, not its bytes.
  if (nfq_set_mode(q.handle, NFQNL_COPY_META, 0) < 0) fail("nfq_set_mode");
  if (nfq_set_queue_maxlen(q.handle, static_cast<std::uint32_t>(capacity)) < 0) fail("nfq_set_queue_maxlen");
  // A burst of queued packets must not overrun the socket (ENOBUFS loses their ids for good).
  nfnl_rcvbufsiz(nfq_nfnlh(nfq), 8 * 1024 * 1024);
  const int fd = nfq_fd(nfq);
  std::cout << "ready" << std::endl;

  const auto start = ld::Clock::now();
  const auto end = start + duration_cast<ld::Clock::duration>(duration<double>(lifetime_s));
  long blackouts_told = 0;
  std::array<char, 65536> buffer{};
  while (!sunfleet::process::stop_requested() && ld::Clock::now() < end) {
    auto wake = std::min(end, ld::Clock::now() + milliseconds(50));
    if (const auto next = line.next_release()) wake = std::min(wake, *next);
    const auto wait = duration_cast<milliseconds>(wake - ld::Clock::now()).count();
    pollfd p{.fd = fd, .events = POLLIN, .revents = 0};
    if (::poll(&p, 1, static_cast<int>(std::max<long>(wait, 0))) > 0) {
      for (;;) {
        const ssize_t n = ::recv(fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
        if (n > 0) {
          nfq_handle_packet(nfq, buffer.data(), static_cast<int>(n));
        } else if (n < 0 && errno == ENOBUFS) {
          std::cerr << "link_delay: the queue overran its socket; the kernel dropped packets" << std::endl;
        } else {
          break;
        }
      }
    }
    const auto now = ld::Clock::now();
    const auto since = duration_cast<milliseconds>(now - start);
    for (; blackouts_told < blackouts.begun(since); ++blackouts_told) {
      const auto at = blackouts.first + blackouts_told * blackouts.period;
      std::cout << "blackout " << blackouts_told + 1 << " at " << duration<double>(at).count() << " s" << std::endl;
    }
    const bool dark = blackouts.dark(since);
    for (const std::uint32_t id : line.due(now)) {
      nfq_set_verdict(q.handle, id, dark ? NF_DROP : NF_ACCEPT, 0, nullptr);
      ++(dark ? counts.dropped_dark : counts.passed);
    }
  }
  // Whatever is still held is dropped with the queue, as a link that goes away drops it.
  nfq_destroy_queue(q.handle);
  nfq_close(nfq);
  std::cout << "passed " << counts.passed << " dropped_dark " << counts.dropped_dark << " dropped_full "
            << counts.dropped_full << " blackouts " << blackouts_told << std::endl;
  return 0;
}

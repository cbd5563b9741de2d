// The daemon's targets, measured on the daemon's own wiring (daemon/session.hpp) with the
// shipped default model:
//  1. sample in to UDP datagram out, through a loopback socket: the demo played in real
//     time, VMC and plain OSC published to receivers in this process; for each tick, the
//     arrival of its last datagram minus the earliest its last sample can have arrived
//     (the oldest sample handed over in the loop round that produced it: an upper bound),
//     next to the tracker's own time per tick in the same run;
//  2. replay as fast as possible, recording a BVH (what the daemon allows at that pace) and
//     with no publisher, as multiples of real time;
//  3. this process's peak resident memory.
//   daemon_bench [seconds of real-time run, default 20]
#include <pthread.h>
#include <sched.h>
#include <sys/uio.h>
#include <time.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "daemon/session.hpp"
#include "tests/support/udp_receiver.hpp"

namespace sparsebody {
namespace {

// A loopback UDP receiver on its own thread: the arrival time of each tick's last datagram.
// The plain OSC frame message, first in a tick's first datagram, carries the tick number;
// the datagrams after it until the next frame message are the same tick's (loopback keeps
// their order).
class FrameReceiver {
 public:
  FrameReceiver() {
    fd_ = socket_.fd();
    port_ = socket_.port();
    timeval tv{0, 100000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    // The kernel stamps each datagram as it reaches the socket: the time it was out,
    // whenever this thread gets round to reading it.
    const int on = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
    timespec rt{}, mono{};
    ::clock_gettime(CLOCK_REALTIME, &rt);
    ::clock_gettime(CLOCK_MONOTONIC, &mono);
    realtime_minus_monotonic_ = (rt.tv_sec - mono.tv_sec) * kNsPerSecond + (rt.tv_nsec - mono.tv_nsec);
    thread_ = std::thread([this] { run(); });
  }
  ~FrameReceiver() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::uint16_t port() const { return port_; }
  std::map<std::uint64_t, TimeNs> arrivals() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return arrivals_;
  }
  std::uint64_t datagrams() const { return datagrams_; }

 private:
  void run() {
    std::vector<unsigned char> b(65536);
    alignas(cmsghdr) char control[256];
    while (!stop_) {
      iovec io{b.data(), b.size()};
      msghdr msg{};
      msg.msg_iov = &io;
      msg.msg_iovlen = 1;
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      const ssize_t n = ::recvmsg(fd_, &msg, 0);
      if (n <= 0) continue;
      TimeNs at = monotonic_now();
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c))
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
          timespec ts{};
          std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
          at = ts.tv_sec * kNsPerSecond + ts.tv_nsec - realtime_minus_monotonic_;
        }
      ++datagrams_;
      // "#bundle" (8) + timetag (8) + size (4), then "/sparsebody/frame" (20) ",hhiiiiii" (12),
      // the tick time (8) and the tick number (8).
      static constexpr char kFrame[] = "/sparsebody/frame";
      if (n >= 68 && std::memcmp(b.data() + 20, kFrame, sizeof kFrame) == 0) {
        current_ = 0;
        for (int k = 0; k < 8; ++k) current_ = (current_ << 8) | b[static_cast<std::size_t>(60 + k)];
        has_current_ = true;
      }
      if (has_current_) arrivals_[current_] = at;
    }
  }
  testing::UdpReceiver socket_;
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> datagrams_{0};
  std::map<std::uint64_t, TimeNs> arrivals_;
  std::uint64_t current_ = 0;
  bool has_current_ = false;
  TimeNs realtime_minus_monotonic_ = 0;
  std::thread thread_;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// VMC first and plain OSC last: the OSC receiver's last datagram of a tick is the tick's
// last datagram of all.
DaemonConfig config_with(SourceConfig source, std::uint16_t osc_port, std::uint16_t vmc_port) {
  DaemonConfig c;
  c.file = "daemon_bench";
  c.calibration_file = "/nonexistent/calibration.toml";  // the standard skeleton
  c.sources.push_back(source);
  PublisherConfig p;
  p.kind = PublisherConfig::Kind::vmc;
  p.port = vmc_port;
  c.publishers.push_back(p);
  p.kind = PublisherConfig::Kind::osc;
  p.port = osc_port;
  c.publishers.push_back(p);
  return c;
}

long peak_resident_kb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

// The machine's own share: how late a thread of the same priority wakes from the 0.5 ms
// sleep the pipeline thread takes between rounds, measured right after the run.
void print_sleep_baseline(bool fifo) {
  std::vector<double> late;
  std::thread t([&] {
    if (fifo) {
      const sched_param p{10};
      pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    }
    for (int i = 0; i < 20000; ++i) {
      const TimeNs t0 = monotonic_now();
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      late.push_back(static_cast<double>(monotonic_now() - t0 - 500'000) / 1e6);
    }
  });
  t.join();
  std::printf("  baseline, this machine: a 0.5 ms sleep wakes late by p50 %.3f ms, p99 %.3f ms, "
              "p99.9 %.3f ms, max %.3f ms\n",
              percentile(late, 0.5), percentile(late, 0.99), percentile(late, 0.999),
              percentile(late, 1.0));
}

int run(double seconds) {
  // 1. Real time, through loopback.
  {
    FrameReceiver osc, vmc;
    SourceConfig demo;
    demo.kind = SourceConfig::Kind::demo;
    demo.demo_seconds = 20.0;
    auto session = Session::create(config_with(demo, osc.port(), vmc.port()));
    if (!session) {
      std::fprintf(stderr, "daemon_bench: %s\n", session.error().message.c_str());
      return 1;
    }
    session.value()->start();
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    (void)session.value()->stop();
    const auto arrivals = osc.arrivals();
    auto snapshot = std::make_unique<SessionSnapshot>();
    session.value()->snapshot(*snapshot);
    std::vector<double> to_arrival, to_sent;
    for (const TickTiming& t : session.value()->recent_timings()) {
      to_sent.push_back(static_cast<double>(t.sent_ns - t.ready_after_ns) / 1e6);
      if (auto it = arrivals.find(t.index); it != arrivals.end())
        to_arrival.push_back(static_cast<double>(it->second - t.ready_after_ns) / 1e6);
    }
    std::printf("real time, %.0f s of the demo, VMC + plain OSC to loopback receivers:\n", seconds);
    std::printf("  ticks %llu, received %zu; pipeline thread %s\n",
                static_cast<unsigned long long>(snapshot->ticks), to_arrival.size(),
                snapshot->realtime_priority ? "SCHED_FIFO" : "normal priority (no real-time right)");
    std::printf("  sample in to last datagram received: p50 %.3f ms, p99 %.3f ms, max %.3f ms\n",
                percentile(to_arrival, 0.5), percentile(to_arrival, 0.99), percentile(to_arrival, 1.0));
    std::printf("  sample in to last datagram sent:     p50 %.3f ms, p99 %.3f ms\n",
                percentile(to_sent, 0.5), percentile(to_sent, 0.99));
    std::printf("  tracker's own time per tick:         p50 %.3f ms, p99 %.3f ms (10 us bins)\n",
                snapshot->compute.percentile_ms(0.5), snapshot->compute.percentile_ms(0.99));
    std::printf("  p99 sample-to-datagram / p99 tracker tick: %.1fx\n",
                percentile(to_arrival, 0.99) / std::max(1e-9, snapshot->compute.percentile_ms(0.99)));
    print_sleep_baseline(snapshot->realtime_priority);
  }
  // 2. As fast as possible: what the daemon allows then, recording a BVH, and the session
  //    alone (no publisher) as the baseline.
  for (const bool record : {false, true}) {
    SourceConfig demo;
    demo.kind = SourceConfig::Kind::demo;
    demo.demo_seconds = 120.0;
    demo.pace = SourceConfig::Pace::as_fast_as_possible;
    demo.loop = false;
    DaemonConfig c;
    c.file = "daemon_bench";
    c.calibration_file = "/nonexistent/calibration.toml";
    c.sources.push_back(demo);
    const std::string path = "/tmp/daemon_bench_" + std::to_string(::getpid()) + ".bvh";
    if (record) {
      PublisherConfig p;
      p.kind = PublisherConfig::Kind::bvh;
      p.path = path;
      p.overwrite = true;
      c.publishers.push_back(p);
    }
    auto session = Session::create(c);
    if (!session) return 1;
    const auto t0 = std::chrono::steady_clock::now();
    session.value()->start();
    while (!session.value()->finished()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    (void)session.value()->stop();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto snapshot = std::make_unique<SessionSnapshot>();
    session.value()->snapshot(*snapshot);
    const double played = static_cast<double>(snapshot->ticks) / session.value()->rate_hz();
    std::printf("as fast as possible, %.0f s of the demo, %s:\n", played,
                record ? "recorded as BVH" : "no publisher");
    std::printf("  %llu ticks in %.3f s: %.0fx real time\n",
                static_cast<unsigned long long>(snapshot->ticks), wall, played / wall);
    std::remove(path.c_str());
  }
  std::printf("peak resident memory of this process: %.1f MB\n",
              static_cast<double>(peak_resident_kb()) / 1024.0);
  return 0;
}

}  // namespace
}  // namespace sparsebody

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 20.0;
  return sparsebody::run(seconds > 0 ? seconds : 20.0);
}

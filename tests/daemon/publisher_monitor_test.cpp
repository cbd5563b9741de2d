#include "daemon/publisher_monitor.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <sstream>

#include "publish/udp_sender.hpp"

namespace sparsebody {
namespace {

class FakePublisher final : public Publisher {
 public:
  std::string_view kind() const override { return "vmc"; }
  const std::string& target() const override { return target_; }
  void publish(const TrackerTick&, const PublishContext&) noexcept override {}
  PublisherStats stats() const noexcept override { return stats_; }
  PublisherStats stats_;

 private:
  std::string target_ = "127.0.0.1:39539";
};

class PublisherMonitorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log_);
    auto logger = std::make_shared<spdlog::logger>("test", sink);
    logger->set_pattern("%l %v");
    previous_ = spdlog::default_logger();
    spdlog::set_default_logger(logger);
  }
  void TearDown() override { spdlog::set_default_logger(previous_); }
  std::string take_log() {
    std::string s = log_.str();
    log_.str("");
    return s;
  }
  std::ostringstream log_;
  std::shared_ptr<spdlog::logger> previous_;
};

constexpr TimeNs kSecond = kNsPerSecond;

TEST_F(PublisherMonitorTest, LogsTheFirstFailureAtOnceThenSummariesThenTheRecovery) {
  std::vector<std::unique_ptr<Publisher>> publishers;
  publishers.push_back(std::make_unique<FakePublisher>());
  auto& p = static_cast<FakePublisher&>(*publishers[0]);
  PublisherMonitor monitor;
  monitor.watch(publishers);

  p.stats_.send.datagrams = 100;
  monitor.check(1 * kSecond);
  EXPECT_EQ(take_log(), "") << "nothing failed";

  p.stats_.send.refused = 3;
  p.stats_.send.last_error = ECONNREFUSED;
  monitor.check(2 * kSecond);
  const std::string first = take_log();
  EXPECT_NE(first.find("warning vmc 127.0.0.1:39539: 3 datagrams not delivered (Connection refused); "
                       "nothing listens on that port"),
            std::string::npos)
      << first;

  p.stats_.send.refused = 50;  // still failing, within 10 s of the last line: quiet
  monitor.check(3 * kSecond);
  monitor.check(11 * kSecond);
  EXPECT_EQ(take_log(), "");

  monitor.check(12 * kSecond);  // 10 s on: one summary of what failed since
  EXPECT_NE(take_log().find(": 47 datagrams not delivered"), std::string::npos);

  p.stats_.send.datagrams = 130;  // delivering again, no new failure
  monitor.check(13 * kSecond);
  EXPECT_NE(take_log().find("info vmc 127.0.0.1:39539: sending again"), std::string::npos);
  monitor.check(30 * kSecond);
  EXPECT_EQ(take_log(), "");
}

TEST_F(PublisherMonitorTest, SaysWhatToDoForEachKindOfFailure) {
  std::vector<std::unique_ptr<Publisher>> publishers;
  publishers.push_back(std::make_unique<FakePublisher>());
  auto& p = static_cast<FakePublisher&>(*publishers[0]);
  PublisherMonitor monitor;
  monitor.watch(publishers);
  p.stats_.send.unreachable = 1;
  p.stats_.send.last_error = ENETUNREACH;
  monitor.check(kSecond);
  EXPECT_NE(take_log().find("no route to that host"), std::string::npos);
  p.stats_.send.full = 1;
  p.stats_.send.last_error = EAGAIN;
  monitor.check(20 * kSecond);
  EXPECT_NE(take_log().find("the socket buffer is full"), std::string::npos);
  p.stats_.dropped = 2;
  monitor.check(40 * kSecond);
  EXPECT_NE(take_log().find("2 ticks not published"), std::string::npos);
}

TEST(SendErrors, AreCountedByKind) {
  EXPECT_EQ(classify_send_error(ECONNREFUSED), SendFailure::refused);
  for (int e : {EHOSTUNREACH, ENETUNREACH, ENETDOWN, EHOSTDOWN})
    EXPECT_EQ(classify_send_error(e), SendFailure::unreachable) << e;
  for (int e : {EAGAIN, EWOULDBLOCK, ENOBUFS}) EXPECT_EQ(classify_send_error(e), SendFailure::full) << e;
  EXPECT_EQ(classify_send_error(EMSGSIZE), SendFailure::other);
}

}  // namespace
}  // namespace sparsebody

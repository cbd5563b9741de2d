// The web viewer's server over real sockets on loopback: the page's files and what it
// refuses, the WebSocket stream (hello, ticks, status, calibration), and that a slow or
// stalled browser loses only its own ticks.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <atomic>
#include <chrono>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>

#include "tests/support/temp_dir.hpp"
#include "tests/support/ws_client.hpp"
#include "viewer/view_access.hpp"
#include "viewer/view_messages.hpp"
#include "viewer/view_server.hpp"
#include "viewer/web_root.hpp"

namespace sparsebody {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::TempDir;
using testing::WsClient;
namespace http = boost::beast::http;

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A page folder as install-deps leaves one: the page and three.js.
void make_root(const std::filesystem::path& root) {
  write_file(root / "index.html", "<!doctype html><title>sparsebody</title>");
  write_file(root / "viewer.js", "export const x = 1;");
  write_file(root / "node_modules/three/build/three.module.js", "export const REVISION = '0';");
  write_file(root / "node_modules/secret.js", "no");
  write_file(root / ".hidden", "no");
}

struct Reply {
  unsigned status = 0;
  std::string content_type;
  std::string frame_options;
  std::string security_policy;
  std::string body;
  std::uint64_t content_length = 0;
};

Reply request(std::uint16_t port, http::verb method, const std::string& target,
              const std::string& host = "") {
  namespace beast = boost::beast;
  boost::asio::io_context io;
  beast::tcp_stream stream(io);
  stream.connect({boost::asio::ip::make_address("127.0.0.1"), port});
  http::request<http::empty_body> req{method, target, 11};
  req.set(http::field::host, host.empty() ? "127.0.0.1:" + std::to_string(port) : host);
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.skip(method == http::verb::head);
  http::read(stream, buffer, parser);
  const auto& res = parser.get();
  return {res.result_int(), std::string(res[http::field::content_type]), std::string(res["X-Frame-Options"]),
          std::string(res["Content-Security-Policy"]), res.body(),
          res.has_content_length() ? std::stoull(std::string(res[http::field::content_length])) : 0};
}

ViewTick tick_at(std::uint64_t i) {
  ViewTick t;
  t.index = i;
  t.t_s = static_cast<double>(i) / 30.0;
  t.valid = true;
  for (std::size_t j = 0; j < kJointCount; ++j) t.joints[j] = {0.01f * static_cast<float>(i), 0.05f * static_cast<float>(j), 0.5f};
  t.devices[0].position = {0.0f, 1.6f, 0.0f};
  t.devices[0].state = DeviceState::interpolated;
  t.latency_ms = 0.25f;
  return t;
}

class ViewServerTest : public ::testing::Test {
 protected:
  void start(ViewServerOptions o = {}, ViewServerHooks hooks = {}) {
    make_root(dir_.path());
    o.port = 0;
    o.root = dir_.path();
    if (!hooks.hello) hooks.hello = [] { return ViewHello{"daemon", "test", 30.0, false, true}; };
    if (!hooks.status) hooks.status = [] { return std::pair{json{{"ticks", 7}}, std::string("seven ticks\n")}; };
    auto s = ViewServer::start(o, feed_, std::move(hooks));
    ASSERT_TRUE(s) << s.error().message;
    server_ = std::move(s.value());
  }
  std::string origin() const { return "http://127.0.0.1:" + std::to_string(server_->port()); }

  TempDir dir_;
  std::shared_ptr<ViewFeed> feed_ = std::make_shared<ViewFeed>();
  std::unique_ptr<ViewServer> server_;
};

TEST_F(ViewServerTest, ServesThePageAndThreeFromDisk) {
  start();
  const Reply page = request(server_->port(), http::verb::get, "/");
  EXPECT_EQ(page.status, 200u);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_NE(page.body.find("<title>sparsebody</title>"), std::string::npos);
  // No other site may frame it (a click on Calibrate through a transparent frame).
  EXPECT_EQ(page.frame_options, "DENY");
  EXPECT_EQ(page.security_policy, "frame-ancestors 'none'");
  const Reply three = request(server_->port(), http::verb::get, "/vendor/three/build/three.module.js");
  EXPECT_EQ(three.status, 200u);
  EXPECT_EQ(three.content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(three.body, "export const REVISION = '0';");
  const Reply head = request(server_->port(), http::verb::head, "/viewer.js");
  EXPECT_EQ(head.status, 200u);
  EXPECT_EQ(head.content_length, std::string("export const x = 1;").size());
  EXPECT_TRUE(head.body.empty());
  EXPECT_EQ(request(server_->port(), http::verb::get, "/viewer.js?v=2").status, 200u);
}

TEST_F(ViewServerTest, RefusesWhatIsNotThePage) {
  start();
  const std::uint16_t port = server_->port();
  for (const char* target : {"/../index.html", "/node_modules/secret.js", "/.hidden", "/missing.js",
                             "/vendor/three/../../secret.js", "/vendor/", "//etc/passwd", "/%2e%2e/x"})
    EXPECT_EQ(request(port, http::verb::get, target).status, 404u) << target;
  const Reply post = request(port, http::verb::post, "/");
  EXPECT_EQ(post.status, 405u);
  EXPECT_GE(server_->stats().refused, 1u);
}

TEST_F(ViewServerTest, AnswersOnlyItsAddressNotAName) {
  start();
  const std::uint16_t port = server_->port();
  EXPECT_EQ(request(port, http::verb::get, "/", "localhost:" + std::to_string(port)).status, 200u);
  EXPECT_EQ(request(port, http::verb::get, "/", "[::1]:" + std::to_string(port)).status, 200u);
  // A DNS name rebound to 127.0.0.1 by a page elsewhere, and a LAN address on loopback.
  EXPECT_EQ(request(port, http::verb::get, "/", "attacker.example:" + std::to_string(port)).status, 403u);
  EXPECT_EQ(request(port, http::verb::get, "/", "192.168.1.20:" + std::to_string(port)).status, 403u);
}

TEST(ViewHostRules, HostAndOriginChecks) {
  EXPECT_TRUE(allowed_view_host("127.0.0.1:39545", "127.0.0.1"));
  EXPECT_TRUE(allowed_view_host("LOCALHOST", "127.0.0.1"));
  EXPECT_FALSE(allowed_view_host("", "127.0.0.1"));
  EXPECT_FALSE(allowed_view_host("127.0.0.1:39a", "127.0.0.1"));
  EXPECT_FALSE(allowed_view_host("[::1", "127.0.0.1"));
  EXPECT_FALSE(allowed_view_host("10.0.0.2:80", "127.0.0.1"));
  EXPECT_TRUE(allowed_view_host("10.0.0.2:80", "0.0.0.0"));  // the LAN, by address
  EXPECT_FALSE(allowed_view_host("pc.local:80", "0.0.0.0"));
  EXPECT_TRUE(allowed_view_origin("", "127.0.0.1:1"));
  EXPECT_TRUE(allowed_view_origin("http://127.0.0.1:1", "127.0.0.1:1"));
  EXPECT_FALSE(allowed_view_origin("http://127.0.0.1:2", "127.0.0.1:1"));
  EXPECT_FALSE(allowed_view_origin("https://evil.example", "127.0.0.1:1"));
  EXPECT_FALSE(allowed_view_origin("null", "127.0.0.1:1"));
}

TEST(WebRoot, ResolvesOnlyThePagesFiles) {
  const std::filesystem::path root = "/srv/page";
  EXPECT_EQ(resolve_web_file(root, "/"), root / "index.html");
  EXPECT_EQ(resolve_web_file(root, "/style.css"), root / "style.css");
  EXPECT_EQ(resolve_web_file(root, "/vendor/three/examples/jsm/controls/OrbitControls.js"),
            root / "node_modules/three/examples/jsm/controls/OrbitControls.js");
  for (const char* bad : {"", "x", "/..", "/a/../b", "/a//b", "/a/", "/.git/config", "/a b", "/a\\b",
                          "/node_modules/three/package.json"})
    EXPECT_FALSE(resolve_web_file(root, bad)) << bad;
  EXPECT_EQ(web_content_type("a.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(web_content_type("a.bin"), "application/octet-stream");
}

TEST(WebRoot, SaysWhatIsMissing) {
  TempDir dir;
  auto none = find_web_root(dir.path().string());
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("index.html"), std::string::npos) << none.error().message;
  write_file(dir.path() / "index.html", "x");
  auto no_three = find_web_root(dir.path().string());
  ASSERT_FALSE(no_three);
  EXPECT_NE(no_three.error().message.find("npm ci"), std::string::npos) << no_three.error().message;
  write_file(dir.path() / "node_modules/three/build/three.module.js", "x");
  EXPECT_TRUE(find_web_root(dir.path().string()));
}

TEST(ViewMessages, TicksAreJsonWithNullForWhatIsNotFinite) {
  ViewTick t = tick_at(3);
  t.joints[4][1] = std::numeric_limits<float>::infinity();
  const json j = json::parse(view_tick_json(t));
  EXPECT_EQ(j["type"], "tick");
  EXPECT_EQ(j["index"], 3);
  ASSERT_EQ(j["joints"].size(), 3 * kJointCount);
  EXPECT_TRUE(j["joints"][4 * 3 + 1].is_null());
  EXPECT_NEAR(j["joints"][3 * 3].get<double>(), 0.03, 1e-4);
  EXPECT_FALSE(j.contains("truth"));
  ASSERT_EQ(j["devices"].size(), kDeviceCount);
  EXPECT_EQ(j["devices"][0]["state"], "interpolated");
  EXPECT_EQ(j["devices"][1]["state"], "lost");
  EXPECT_EQ(j["devices"][0]["q"].size(), 4u);
  EXPECT_TRUE(json::parse(view_tick_json(ViewTick{}))["latency_ms"].is_null());
  t.has_truth = true;
  EXPECT_EQ(json::parse(view_tick_json(t))["truth"].size(), 3 * kJointCount);

  const json hello = json::parse(view_hello_json({"file", "take.bvh", 30.0, true, false}));
  EXPECT_EQ(hello["joints"].size(), kJointCount);
  EXPECT_EQ(hello["parents"][0], -1);
  EXPECT_EQ(hello["joints"][15], "head");
  // Bytes that are not UTF-8 (a device's name) are replaced, not thrown on.
  const json status = json::parse(view_status_json(json{{"name", "bad\xff"}}, "text\xfe", {1, 2, 3}));
  EXPECT_EQ(status["viewer"]["dropped"], 3);
  EXPECT_EQ(parse_view_request(R"({"type":"calibrate"})"), "calibrate");
  EXPECT_EQ(parse_view_request("{\"type\":1}"), "");
  EXPECT_EQ(parse_view_request("not json"), "");
}

TEST_F(ViewServerTest, StreamsHelloTicksAndStatus) {
  ViewServerOptions o;
  o.status_every = 100ms;
  start(o);
  WsClient page(server_->port(), origin());
  ASSERT_EQ(page.handshake(), "");
  const auto hello = page.read();
  ASSERT_TRUE(hello);
  EXPECT_EQ((*hello)["type"], "hello");
  EXPECT_EQ((*hello)["title"], "test");
  EXPECT_EQ((*hello)["can_calibrate"], false);  // no calibrate hook
  for (std::uint64_t i = 0; i < 5; ++i) ASSERT_TRUE(feed_->push(tick_at(i)));
  for (std::uint64_t i = 0; i < 5; ++i) {
    const auto tick = page.read_type("tick");
    ASSERT_TRUE(tick) << i;
    EXPECT_EQ((*tick)["index"], i);
    EXPECT_NEAR((*tick)["joints"][0].get<double>(), 0.01 * static_cast<double>(i), 1e-4);
  }
  // A status built while the last tick was still being written counts it as not sent yet.
  std::optional<json> status;
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < until && (!status || (*status)["viewer"]["sent"] != 5))
    status = page.read_type("status", 1s);
  ASSERT_TRUE(status);
  EXPECT_EQ((*status)["text"], "seven ticks\n");
  EXPECT_EQ((*status)["status"]["ticks"], 7);
  EXPECT_EQ((*status)["viewer"]["browsers"], 1);
  EXPECT_EQ((*status)["viewer"]["sent"], 5);
  EXPECT_EQ(server_->stats().browsers, 1);
  EXPECT_EQ(server_->stats().ticks_in, 5u);
}

TEST_F(ViewServerTest, RefusesAStreamFromAnotherSite) {
  start();
  WsClient other(server_->port(), "https://evil.example");
  EXPECT_NE(other.handshake(), "");
  WsClient wrong_path(server_->port(), origin());
  EXPECT_NE(wrong_path.handshake("/other"), "");
  // Not a browser: no Origin.
  WsClient tool(server_->port(), "");
  EXPECT_EQ(tool.handshake(), "");
  EXPECT_GE(server_->stats().refused, 2u);
}

TEST_F(ViewServerTest, CalibrateButtonRunsTheHook) {
  std::atomic<int> calls{0};
  ViewServerHooks hooks;
  hooks.calibrate = [&calls] {
    ++calls;
    return std::pair{true, std::string("stand still")};
  };
  start({}, std::move(hooks));
  WsClient page(server_->port(), origin());
  ASSERT_EQ(page.handshake(), "");
  EXPECT_EQ((*page.read_type("hello"))["can_calibrate"], true);
  page.send(R"({"type":"calibrate"})");
  const auto reply = page.read_type("calibration");
  ASSERT_TRUE(reply);
  EXPECT_EQ((*reply)["ok"], true);
  EXPECT_EQ((*reply)["message"], "stand still");
  EXPECT_EQ(calls.load(), 1);
  page.send("garbage");
  // Pressed again at once: not a second calibration (a page, or a script, repeating it).
  page.send(R"({"type":"calibrate"})");
  const auto again = page.read_type("calibration");
  ASSERT_TRUE(again);
  EXPECT_EQ((*again)["ok"], false);
  EXPECT_NE((*again)["message"].get<std::string>().find("a moment ago"), std::string::npos);
  EXPECT_EQ(calls.load(), 1);
  std::this_thread::sleep_for(1100ms);
  page.send(R"({"type":"calibrate"})");
  ASSERT_TRUE(page.read_type("calibration"));
  EXPECT_EQ(calls.load(), 2);
  EXPECT_GE(server_->stats().refused, 1u);  // the garbage
}

TEST_F(ViewServerTest, ASlowBrowserLosesOnlyItsOwnTicks) {
  ViewServerOptions o;
  o.stalled_after = 60s;  // slow, not stalled: it stays
  start(o);
  WsClient slow(server_->port(), origin(), 4096);  // never reads
  ASSERT_EQ(slow.handshake(), "");
  WsClient reader(server_->port(), origin());
  ASSERT_EQ(reader.handshake(), "");
  ASSERT_TRUE(reader.read_type("hello"));
  while (server_->stats().browsers < 2) std::this_thread::sleep_for(1ms);
  constexpr std::uint64_t kTicks = 5000;
  std::uint64_t received = 0;
  std::uint64_t next = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kTicks; ++i) {
      // Faster than real time, but not in bursts larger than a browser's queue, which a
      // reader that keeps up would not see either; the feed is not under test.
      while (!feed_->push(tick_at(i))) std::this_thread::sleep_for(1ms);
      std::this_thread::sleep_for(500us);
    }
  });
  bool in_order = true;
  while (received < kTicks) {
    const auto t = reader.read_type("tick", 10s);
    if (!t) break;
    in_order = in_order && (*t)["index"] == next;
    ++next;
    ++received;
  }
  producer.join();
  EXPECT_EQ(received, kTicks);  // the reader got every tick, in order
  EXPECT_TRUE(in_order);
  const ViewServerStats st = server_->stats();
  std::cout << "the slow browser lost " << st.ticks_dropped << " of " << kTicks
            << " ticks; the reader got " << received << ", in order\n";
  EXPECT_GT(st.ticks_dropped, 0u);  // the slow one lost some
  EXPECT_EQ(st.ticks_in, kTicks);
  EXPECT_EQ(st.browsers, 2);
}

TEST_F(ViewServerTest, AStalledBrowserIsClosed) {
  ViewServerOptions o;
  o.max_queued_ticks = 4;
  o.stalled_after = 300ms;
  o.status_every = 50ms;
  start(o);
  WsClient stalled(server_->port(), origin(), 4096);
  ASSERT_EQ(stalled.handshake(), "");
  while (server_->stats().browsers < 1) std::this_thread::sleep_for(1ms);
  const auto until = std::chrono::steady_clock::now() + 10s;
  for (std::uint64_t i = 0; server_->stats().stalled == 0 && std::chrono::steady_clock::now() < until; ++i) {
    (void)feed_->push(tick_at(i));
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_EQ(server_->stats().stalled, 1u);
  while (server_->stats().browsers > 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(5ms);
  EXPECT_EQ(server_->stats().browsers, 0);
}

// A browser that takes nothing holds at most its ticks, one status and its replies: the
// status twice a second does not pile up while it is waited on.
TEST_F(ViewServerTest, AStuckBrowsersQueueStaysBounded) {
  ViewServerOptions o;
  o.status_every = 5ms;
  o.stalled_after = 60s;
  start(o);
  WsClient stuck(server_->port(), origin(), 4096);
  ASSERT_EQ(stuck.handshake(), "");
  while (server_->stats().browsers < 1) std::this_thread::sleep_for(1ms);
  // Until its socket's buffers are full and its queue overflows, then as long again.
  std::int64_t most = 0;
  std::uint64_t i = 0;
  const auto until = std::chrono::steady_clock::now() + 20s;
  for (std::uint64_t after = 0; after < 2000 && std::chrono::steady_clock::now() < until; ++i) {
    (void)feed_->push(tick_at(i));
    if (i % 8 == 0) std::this_thread::sleep_for(1ms);
    most = std::max(most, server_->stats().queued);
    after += server_->stats().ticks_dropped > 0;
  }
  EXPECT_GT(server_->stats().ticks_dropped, 0u) << i << " ticks";  // it did fill up
  EXPECT_LE(most, static_cast<std::int64_t>(o.max_queued_ticks) + 3);  // ticks, a status, the hello, one in flight
  EXPECT_EQ(server_->stats().browsers, 1);
}

// The documented limits, at their defaults: 16 browsers, 32 connections in all.
TEST_F(ViewServerTest, DefaultLimitsAreSixteenBrowsersAndThirtyTwoConnections) {
  start();
  std::vector<std::unique_ptr<WsClient>> pages;
  for (int i = 0; i < 16; ++i) {
    pages.push_back(std::make_unique<WsClient>(server_->port(), origin()));
    ASSERT_EQ(pages.back()->handshake(), "") << i;
  }
  WsClient seventeenth(server_->port(), origin());
  EXPECT_NE(seventeenth.handshake(), "");
  while (server_->stats().browsers < 16) std::this_thread::sleep_for(1ms);
  // 16 more connections that send nothing yet are held (within the 5 s request timeout)...
  boost::asio::io_context io;  // before the sockets: they are destroyed first
  std::vector<std::unique_ptr<boost::asio::ip::tcp::socket>> idle;
  for (int i = 0; i < 16; ++i) {
    idle.push_back(std::make_unique<boost::asio::ip::tcp::socket>(io));
    idle.back()->connect({boost::asio::ip::make_address("127.0.0.1"), server_->port()});
  }
  std::this_thread::sleep_for(200ms);
  // ...and the 33rd is closed at once.
  boost::asio::ip::tcp::socket extra(io);
  extra.connect({boost::asio::ip::make_address("127.0.0.1"), server_->port()});
  pollfd p{extra.native_handle(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 2000), 1) << "the 33rd connection was not closed";
  char byte = 0;
  EXPECT_LE(::recv(extra.native_handle(), &byte, 1, 0), 0);
  for (auto& s : idle) {
    pollfd q{s->native_handle(), POLLIN, 0};
    EXPECT_EQ(::poll(&q, 1, 0), 0) << "an idle connection within the limit was closed";
  }
}

TEST_F(ViewServerTest, TooManyBrowsersGetServiceUnavailable) {
  ViewServerOptions o;
  o.max_browsers = 2;
  start(o);
  WsClient a(server_->port(), origin()), b(server_->port(), origin()), c(server_->port(), origin());
  ASSERT_EQ(a.handshake(), "");
  ASSERT_EQ(b.handshake(), "");
  EXPECT_NE(c.handshake(), "");
  EXPECT_EQ(server_->stats().browsers, 2);
}

TEST_F(ViewServerTest, StopClosesEveryBrowser) {
  start();
  WsClient page(server_->port(), origin());
  ASSERT_EQ(page.handshake(), "");
  ASSERT_TRUE(page.read_type("hello"));
  server_->stop();
  EXPECT_FALSE(page.read(2s));
  EXPECT_TRUE(page.closed());
}

TEST(ViewServerStart, SaysWhenThePortIsTaken) {
  TempDir dir;
  make_root(dir.path());
  ViewServerOptions o;
  o.port = 0;
  o.root = dir.path();
  auto first = ViewServer::start(o, std::make_shared<ViewFeed>(), {});
  ASSERT_TRUE(first);
  o.port = first.value()->port();
  auto second = ViewServer::start(o, std::make_shared<ViewFeed>(), {});
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("[viewer] port"), std::string::npos) << second.error().message;
  EXPECT_EQ(first.value()->url(), "http://127.0.0.1:" + std::to_string(o.port) + "/");
}

}  // namespace
}  // namespace sparsebody

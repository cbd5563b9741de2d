// The OSCQuery service over real HTTP (a Boost.Beast client on loopback): the tree VRChat
// reads to decide what to send, HOST_INFO, single attributes, and what it refuses.
#include "drivers/vrchat/oscquery_service.hpp"

#include <gtest/gtest.h>

#include <array>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/support/process.hpp"

namespace sparsebody {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using nlohmann::json;

struct Reply {
  unsigned status = 0;
  std::string body;
};

Reply request(std::uint16_t port, http::verb verb, const std::string& target) {
  asio::io_context io;
  beast::tcp_stream stream(io);
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  http::request<http::empty_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1");
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  return {res.result_int(), res.body()};
}

OscQueryOptions options() {
  OscQueryOptions o;
  o.name = "sparsebody-test";
  o.osc_port = 45678;
  o.methods = {{"/tracking/vrsystem/head/pose", "ffffff", "headset"},
               {"/tracking/vrsystem/leftwrist/pose", "ffffff", ""}};
  return o;
}

TEST(OscQuery, TreeHasEveryContainerAndMethod) {
  const json root = json::parse(oscquery_node_json(options().methods, "/"));
  EXPECT_EQ(root["FULL_PATH"], "/");
  const json& vrsystem = root["CONTENTS"]["tracking"]["CONTENTS"]["vrsystem"];
  EXPECT_EQ(vrsystem["FULL_PATH"], "/tracking/vrsystem");
  EXPECT_EQ(vrsystem["ACCESS"], 0);
  const json& head = vrsystem["CONTENTS"]["head"]["CONTENTS"]["pose"];
  EXPECT_EQ(head["FULL_PATH"], "/tracking/vrsystem/head/pose");
  EXPECT_EQ(head["TYPE"], "ffffff");
  EXPECT_EQ(head["ACCESS"], 2);
  EXPECT_FALSE(head.contains("CONTENTS"));
  EXPECT_EQ(oscquery_node_json(options().methods, "/tracking/vrsystem/"),
            vrsystem.dump());  // a trailing slash names the same node
  EXPECT_EQ(oscquery_node_json(options().methods, "/avatar"), "");
}

TEST(OscQuery, ServesTreeHostInfoAndAttributesOverHttp) {
  auto service = OscQueryService::start(options());
  ASSERT_TRUE(service) << service.error().message;
  const std::uint16_t port = service.value()->port();
  ASSERT_NE(port, 0);

  Reply r = request(port, http::verb::get, "/");
  ASSERT_EQ(r.status, 200u);
  EXPECT_EQ(json::parse(r.body)["CONTENTS"]["tracking"]["FULL_PATH"], "/tracking");

  r = request(port, http::verb::get, "/?HOST_INFO");
  ASSERT_EQ(r.status, 200u);
  const json info = json::parse(r.body);
  EXPECT_EQ(info["NAME"], "sparsebody-test");
  EXPECT_EQ(info["OSC_PORT"], 45678);
  EXPECT_EQ(info["OSC_IP"], "127.0.0.1");  // the address the request came in on
  EXPECT_EQ(info["OSC_TRANSPORT"], "UDP");
  EXPECT_TRUE(info["EXTENSIONS"]["ACCESS"].get<bool>());

  r = request(port, http::verb::get, "/tracking/vrsystem/head/pose?TYPE");
  ASSERT_EQ(r.status, 200u);
  EXPECT_EQ(json::parse(r.body), json({{"TYPE", "ffffff"}}));
  EXPECT_EQ(request(port, http::verb::get, "/tracking/vrsystem/head/pose?RANGE").status, 204u);
  EXPECT_EQ(request(port, http::verb::get, "/avatar/parameters").status, 404u);
  EXPECT_EQ(request(port, http::verb::post, "/").status, 405u);
  const OscQueryStats s = service.value()->stats();
  EXPECT_EQ(s.host_info, 1u);
  EXPECT_EQ(s.not_found, 1u);
  EXPECT_EQ(s.requests, 6u);
}

// A client that connects and says nothing, or sends a header past 8 KiB, holds no one else
// up and is refused.
TEST(OscQuery, SlowAndOversizedClientsDoNotHoldOthers) {
  auto service = OscQueryService::start(options());
  ASSERT_TRUE(service) << service.error().message;
  const std::uint16_t port = service.value()->port();
  asio::io_context io;
  tcp::socket idle(io);
  idle.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(request(port, http::verb::get, "/").status, 200u);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));

  tcp::socket big(io);
  big.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  const std::string header =
      "GET / HTTP/1.1\r\nHost: x\r\nX-Long: " + std::string(20000, 'a') + "\r\n\r\n";
  boost::system::error_code ec;
  asio::write(big, asio::buffer(header), ec);
  EXPECT_TRUE(testing::eventually([&] { return service.value()->stats().refused >= 1; },
                                  std::chrono::seconds(3)));
  EXPECT_EQ(request(port, http::verb::get, "/?HOST_INFO").status, 200u);
}

TEST(OscQuery, HeadHasNoBodyAndARequestWithABodyIsRefused) {
  auto service = OscQueryService::start(options());
  ASSERT_TRUE(service) << service.error().message;
  const std::uint16_t port = service.value()->port();
  asio::io_context io;
  beast::tcp_stream stream(io);
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  http::request<http::empty_body> head{http::verb::head, "/?HOST_INFO", 11};
  http::write(stream, head);
  beast::flat_buffer buffer;
  http::response_parser<http::empty_body> parser;
  parser.skip(true);  // a HEAD reply: the length of a body that is not there
  http::read(stream, buffer, parser);
  EXPECT_EQ(parser.get().result_int(), 200u);
  EXPECT_GT(std::stoul(std::string(parser.get()[http::field::content_length])), 10u);

  tcp::socket with_body(io);
  with_body.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  const std::string post = "GET / HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello";
  asio::write(with_body, asio::buffer(post));
  std::array<char, 64> reply{};
  boost::system::error_code ec;
  EXPECT_EQ(with_body.read_some(asio::buffer(reply), ec), 0u);  // closed, no answer
  EXPECT_TRUE(testing::eventually([&] { return service.value()->stats().refused >= 1; },
                                  std::chrono::seconds(3)));
}

// A client that connects and never asks is closed after 5 s and counted.
TEST(OscQuery, AnIdleClientIsClosedAfterFiveSeconds) {
  auto service = OscQueryService::start(options());
  ASSERT_TRUE(service) << service.error().message;
  asio::io_context io;
  tcp::socket idle(io);
  idle.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), service.value()->port()));
  const auto t0 = std::chrono::steady_clock::now();
  std::array<char, 64> reply{};
  boost::system::error_code ec;
  EXPECT_EQ(idle.read_some(asio::buffer(reply), ec), 0u);  // blocks until the server closes
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_GE(waited, std::chrono::seconds(4));
  EXPECT_LT(waited, std::chrono::seconds(30));
  // Beast closes the socket when the timer fires, before the handler counts it.
  EXPECT_TRUE(testing::eventually([&] { return service.value()->stats().refused == 1; },
                                  std::chrono::seconds(3)));
}

TEST(OscQuery, APortInUseIsAnErrorThatSaysWhatToDo) {
  asio::io_context io;
  tcp::acceptor taken(io,
                      tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));  // no SO_REUSEPORT
  OscQueryOptions o = options();
  o.port = taken.local_endpoint().port();
  auto service = OscQueryService::start(o);
  ASSERT_FALSE(service);
  EXPECT_NE(service.error().message.find("OSCQuery on 127.0.0.1:" + std::to_string(o.port)),
            std::string::npos)
      << service.error().message;
  EXPECT_NE(service.error().message.find("http_port"), std::string::npos)
      << service.error().message;
}

}  // namespace
}  // namespace sparsebody

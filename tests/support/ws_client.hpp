// Test support: a WebSocket client on loopback (Boost.Beast) with reads that time out, as
// the web viewer's page is one: it sends Host and, like a browser, an Origin.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace sparsebody::testing {

class WsClient {
 public:
  // `origin` "" sends none; `receive_buffer` > 0 shrinks the socket's (a slow reader).
  WsClient(std::uint16_t port, std::string origin, int receive_buffer = 0) : ws_(io_) {
    namespace asio = boost::asio;
    auto& socket = boost::beast::get_lowest_layer(ws_).socket();
    socket.open(asio::ip::tcp::v4());
    if (receive_buffer > 0) socket.set_option(asio::socket_base::receive_buffer_size(receive_buffer));
    boost::beast::get_lowest_layer(ws_).connect({asio::ip::make_address("127.0.0.1"), port});
    ws_.set_option(boost::beast::websocket::stream_base::decorator(
        [origin](boost::beast::websocket::request_type& req) {
          if (!origin.empty()) req.set(boost::beast::http::field::origin, origin);
        }));
    host_ = "127.0.0.1:" + std::to_string(port);
  }

  // The handshake's error ("" when it was accepted).
  std::string handshake(const std::string& target = "/stream") {
    boost::beast::error_code ec;
    ws_.handshake(host_, target, ec);
    return ec ? ec.message() : std::string();
  }

  // The next message parsed as JSON, or nullopt when none came within `timeout` (the read
  // stays pending: the next call waits for the same message) or the socket closed.
  std::optional<nlohmann::json> read(std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    if (closed_) return std::nullopt;
    if (!pending_) {
      pending_ = true;
      done_ = false;
      ws_.async_read(buffer_, [this](boost::beast::error_code ec, std::size_t) {
        done_ = true;
        pending_ = false;
        if (ec) closed_ = true;
      });
    }
    io_.restart();
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!done_ && std::chrono::steady_clock::now() < until) io_.run_one_until(until);
    if (!done_ || closed_) return std::nullopt;
    auto j = nlohmann::json::parse(boost::beast::buffers_to_string(buffer_.data()), nullptr, false);
    buffer_.consume(buffer_.size());
    return j;
  }

  // The next message of `type`, skipping others; nullopt after `timeout`.
  std::optional<nlohmann::json> read_type(const std::string& type,
                                          std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      auto m = read(std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()));
      if (!m) return std::nullopt;
      if (m->value("type", "") == type) return m;
    }
    return std::nullopt;
  }

  void send(const std::string& text) {
    ws_.text(true);
    ws_.write(boost::asio::buffer(text));
  }

  bool closed() const { return closed_; }

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  std::string host_;
  bool pending_ = false;
  bool done_ = false;
  bool closed_ = false;
};

}  // namespace sparsebody::testing

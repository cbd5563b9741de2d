// One HTTP/1.1 connection of a small server (Boost.Beast), asynchronous on the server's
// io_context, so that a slow or stalled client never holds another: a request must arrive
// within `timeout` and fit `max_request_bytes`, with no body (these servers only answer
// GET and HEAD); anything else closes the connection, counted as refused. Keep-alive is
// honoured. The server's connection class derives from HttpConnection<Self> and defines
//   void handle(Request&& request);
// which answers with send(response) (any body type) or takes the stream over (a WebSocket
// upgrade) with release_stream().
#pragma once

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

namespace sparsebody {

struct HttpLimits {
  std::size_t max_request_bytes = 8192;
  std::chrono::steady_clock::duration timeout = std::chrono::seconds(5);
};

// What the server counts about its connections; shared by every connection.
struct HttpCounters {
  std::atomic<std::uint64_t> requests{0};  // answered, any status
  std::atomic<std::uint64_t> refused{0};   // malformed, too large, too slow, a body
  std::atomic<int> connections{0};         // open now
};

using HttpRequest = boost::beast::http::request<boost::beast::http::empty_body>;

// A plain-text answer with the status, for errors and refusals.
inline boost::beast::http::response<boost::beast::http::string_body> http_text_response(
    const HttpRequest& req, boost::beast::http::status status, std::string_view text,
    std::string_view content_type = "text/plain; charset=utf-8") {
  namespace http = boost::beast::http;
  http::response<http::string_body> res{status, req.version()};
  res.set(http::field::server, "sparsebody");
  res.set(http::field::content_type, boost::beast::string_view(content_type.data(), content_type.size()));
  res.keep_alive(req.keep_alive());
  res.content_length(text.size());
  if (req.method() != http::verb::head) res.body() = std::string(text);
  return res;
}

template <class Self>
class HttpConnection : public std::enable_shared_from_this<Self> {
 public:
  HttpConnection(boost::asio::ip::tcp::socket socket, HttpCounters& counters, HttpLimits limits)
      : stream_(std::move(socket)), counters_(counters), limits_(limits) {
    ++counters_.connections;
  }
  ~HttpConnection() { --counters_.connections; }
  HttpConnection(const HttpConnection&) = delete;
  HttpConnection& operator=(const HttpConnection&) = delete;

  void start() { read(); }

 protected:
  template <class Body>
  void send(boost::beast::http::response<Body>&& response) {
    namespace http = boost::beast::http;
    ++counters_.requests;
    auto held = std::make_shared<http::response<Body>>(std::move(response));
    stream_.expires_after(limits_.timeout);
    http::async_write(stream_, *held,
                      [self = this->shared_from_this(), held](boost::beast::error_code e, std::size_t) {
                        if (e || !held->keep_alive()) return self->close();
                        self->read();
                      });
  }

  // For an upgrade: the stream, taken over; the connection ends. Bytes read past the
  // request are not passed on: a WebSocket client waits for the 101 before it sends.
  boost::beast::tcp_stream release_stream() {
    stream_.expires_never();
    return std::move(stream_);
  }
  const boost::beast::tcp_stream& stream() const { return stream_; }
  HttpCounters& counters() { return counters_; }

  void close() {
    boost::beast::error_code ignored;
    stream_.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ignored);
    stream_.socket().close(ignored);
  }

 private:
  void read() {
    namespace http = boost::beast::http;
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(limits_.max_request_bytes));
    stream_.expires_after(limits_.timeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = this->shared_from_this()](boost::beast::error_code ec, std::size_t) {
                       self->on_read(ec);
                     });
  }

  void on_read(boost::beast::error_code ec) {
    if (ec == boost::beast::http::error::end_of_stream) return close();
    if (ec) {  // malformed, too large, a body, too slow
      ++counters_.refused;
      return close();
    }
    static_cast<Self*>(this)->handle(parser_->release());
  }

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_{8192};
  std::optional<boost::beast::http::request_parser<boost::beast::http::empty_body>> parser_;
  HttpCounters& counters_;
  HttpLimits limits_;
};

}  // namespace sparsebody

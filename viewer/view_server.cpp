#include "viewer/view_server.hpp"

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <algorithm>
#include <cctype>
#include <deque>
#include <thread>
#include <vector>

#include "core/http_connection.hpp"
#include "core/tcp_listener.hpp"
#include "viewer/web_root.hpp"

namespace sparsebody {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kPumpPeriod = std::chrono::milliseconds(5);
constexpr std::size_t kMaxPageMessageBytes = 4096;  // the page sends {"type":"calibrate"}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// The name in a Host header ("127.0.0.1:39545", "[::1]:39545", "localhost"), or nullopt.
std::optional<std::string_view> host_name(std::string_view header) {
  std::string_view name = header, port;
  if (header.starts_with('[')) {
    const std::size_t close = header.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    name = header.substr(1, close - 1);
    const std::string_view rest = header.substr(close + 1);
    if (!rest.empty()) {
      if (rest.front() != ':') return std::nullopt;
      port = rest.substr(1);
    }
  } else if (const std::size_t colon = header.find(':'); colon != std::string_view::npos) {
    name = header.substr(0, colon);
    port = header.substr(colon + 1);
    if (port.find(':') != std::string_view::npos) return std::nullopt;
  }
  if (name.empty() || !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return name;
}

bool is_loopback_name(std::string_view name) {
  if (iequals(name, "localhost")) return true;
  boost::system::error_code ec;
  const auto a = asio::ip::make_address(std::string(name), ec);
  return !ec && a.is_loopback();
}

struct Shared {
  ViewServerOptions options;
  ViewServerHooks hooks;
  HttpCounters http;
  std::atomic<int> browsers{0};
  std::atomic<std::uint64_t> browsers_seen{0}, ticks_in{0}, ticks_sent{0}, ticks_dropped{0}, stalled{0};
};

class Browser;
using Browsers = std::vector<std::shared_ptr<Browser>>;

// One page's WebSocket: its own queue, written one message at a time.
class Browser : public std::enable_shared_from_this<Browser> {
 public:
  Browser(beast::tcp_stream stream, std::shared_ptr<Shared> shared, Browsers& all)
      : ws_(std::move(stream)), shared_(std::move(shared)), all_(all) {
    ++shared_->browsers;
  }
  ~Browser() { --shared_->browsers; }

  void start(HttpRequest request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& res) { res.set(http::field::server, "sparsebody"); }));
    ws_.read_message_max(kMaxPageMessageBytes);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void deliver(std::shared_ptr<const std::string> text, bool tick) {
    if (done_) return;
    if (tick && queued_ticks_ >= shared_->options.max_queued_ticks) {
      // The oldest tick not being written gives way: the page wants the newest body.
      const auto first = queue_.begin() + (writing_ ? 1 : 0);
      const auto oldest = std::find_if(first, queue_.end(), [](const Item& i) { return i.tick; });
      if (oldest != queue_.end()) {
        queue_.erase(oldest);
        --queued_ticks_;
        ++dropped_;
        ++shared_->ticks_dropped;
      }
    }
    queue_.push_back({std::move(text), tick});
    queued_ticks_ += tick;
    write_next();
  }

  // Closes a browser whose socket has taken nothing for stalled_after.
  void check_stalled(Clock::time_point now) {
    if (done_ || !writing_ || now - write_started_ < shared_->options.stalled_after) return;
    ++shared_->stalled;
    close();
  }

  void close() {
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).socket().close(ignored);
  }

  BrowserCounts counts(int browsers) const { return {browsers, sent_, dropped_}; }

 private:
  struct Item {
    std::shared_ptr<const std::string> text;
    bool tick = false;
  };

  void on_accept(beast::error_code ec) {
    if (ec) {
      ++shared_->http.refused;
      return;
    }
    ++shared_->browsers_seen;
    all_.push_back(shared_from_this());
    ViewHello hello = shared_->hooks.hello ? shared_->hooks.hello() : ViewHello{};
    hello.can_calibrate = hello.can_calibrate && static_cast<bool>(shared_->hooks.calibrate);
    deliver(std::make_shared<const std::string>(view_hello_json(hello)), false);
    read();
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) return finish();  // closed, too large, a protocol error
    const std::string text = beast::buffers_to_string(in_.data());
    in_.consume(in_.size());
    if (parse_view_request(text) == "calibrate" && shared_->hooks.calibrate) {
      const auto [ok, message] = shared_->hooks.calibrate();
      deliver(std::make_shared<const std::string>(view_calibration_json(ok, message)), false);
    } else if (parse_view_request(text) == "calibrate") {
      deliver(std::make_shared<const std::string>(
                  view_calibration_json(false, "this viewer plays a file: there is nothing to calibrate")),
              false);
    } else {
      ++shared_->http.refused;
    }
    read();
  }

  void write_next() {
    if (writing_ || queue_.empty() || done_) return;
    writing_ = true;
    write_started_ = Clock::now();
    ws_.text(true);
    ws_.async_write(asio::buffer(*queue_.front().text),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_write(ec); });
  }

  void on_write(beast::error_code ec) {
    writing_ = false;
    if (ec) return finish();
    if (queue_.front().tick) {
      --queued_ticks_;
      ++sent_;
      ++shared_->ticks_sent;
    }
    queue_.pop_front();
    write_next();
  }

  void finish() {
    if (done_) return;
    done_ = true;
    queue_.clear();
    close();
    const auto me = std::find(all_.begin(), all_.end(), shared_from_this());
    if (me != all_.end()) all_.erase(me);
  }

  websocket::stream<beast::tcp_stream> ws_;
  std::shared_ptr<Shared> shared_;
  Browsers& all_;  // the server's list: the server's thread only
  beast::flat_buffer in_;
  std::deque<Item> queue_;
  std::size_t queued_ticks_ = 0;
  bool writing_ = false;
  bool done_ = false;
  Clock::time_point write_started_{};
  std::uint64_t sent_ = 0;
  std::uint64_t dropped_ = 0;
};

// One HTTP connection: the page's files, or the upgrade to the stream.
class PageConnection : public HttpConnection<PageConnection> {
 public:
  PageConnection(tcp::socket socket, std::shared_ptr<Shared> shared, Browsers& browsers)
      : HttpConnection(std::move(socket), shared->http, {}), shared_(std::move(shared)), browsers_(browsers) {}

  void handle(HttpRequest&& req) {
    const std::string_view host(req[http::field::host].data(), req[http::field::host].size());
    if (!allowed_view_host(host, shared_->options.host))
      return refuse(req, http::status::forbidden,
                    "this server answers only requests to its IP address or localhost\n");
    const std::string_view target(req.target().data(), req.target().size());
    const std::string_view path = target.substr(0, target.find('?'));
    if (websocket::is_upgrade(req)) {
      if (path != "/stream") return refuse(req, http::status::not_found, "the stream is /stream\n");
      const std::string_view origin(req[http::field::origin].data(), req[http::field::origin].size());
      if (!allowed_view_origin(origin, host))
        return refuse(req, http::status::forbidden, "only the viewer's own page may open the stream\n");
      if (shared_->browsers.load() >= shared_->options.max_browsers)
        return refuse(req, http::status::service_unavailable,
                      "too many browsers watch already; close one and reload\n");
      std::make_shared<Browser>(release_stream(), shared_, browsers_)->start(std::move(req));
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      auto res = http_text_response(req, http::status::method_not_allowed, "only GET and HEAD\n");
      res.set(http::field::allow, "GET, HEAD");
      ++counters().refused;
      return send(std::move(res));
    }
    const auto file = resolve_web_file(shared_->options.root, path);
    std::error_code fec;
    if (!file || !std::filesystem::is_regular_file(*file, fec))
      return send(http_text_response(req, http::status::not_found, "not found\n"));
    const std::string_view type = web_content_type(*file);
    const auto headers = [&](auto& res) {
      res.set(http::field::server, "sparsebody");
      res.set(http::field::content_type, beast::string_view(type.data(), type.size()));
      res.set(http::field::cache_control, "no-cache");
      res.set("X-Content-Type-Options", "nosniff");
      res.keep_alive(req.keep_alive());
    };
    if (req.method() == http::verb::head) {
      http::response<http::empty_body> res{http::status::ok, req.version()};
      headers(res);
      res.content_length(std::filesystem::file_size(*file, fec));
      return send(std::move(res));
    }
    http::file_body::value_type body;
    beast::error_code ec;
    body.open(file->c_str(), beast::file_mode::scan, ec);
    if (ec) return send(http_text_response(req, http::status::not_found, "not found\n"));
    http::response<http::file_body> res{std::piecewise_construct, std::make_tuple(std::move(body)),
                                        std::make_tuple(http::status::ok, req.version())};
    headers(res);
    res.prepare_payload();
    send(std::move(res));
  }

 private:
  void refuse(const HttpRequest& req, http::status status, std::string_view why) {
    ++counters().refused;
    auto res = http_text_response(req, status, why);
    res.keep_alive(false);
    send(std::move(res));
  }

  std::shared_ptr<Shared> shared_;
  Browsers& browsers_;
};

class Server final : public ViewServer {
 public:
  Server(const ViewServerOptions& options, std::shared_ptr<ViewFeed> feed, ViewServerHooks hooks)
      : shared_(std::make_shared<Shared>()), feed_(std::move(feed)) {
    shared_->options = options;
    shared_->hooks = std::move(hooks);
  }
  ~Server() override { stop(); }

  Status listen() {
    const ViewServerOptions& o = shared_->options;
    if (Status s = listener_.listen({o.host, o.port, false, "the web viewer", "[viewer] port"}); !s) return s;
    listener_.accept(
        [this](tcp::socket socket) {
          if (shared_->http.connections.load() + shared_->browsers.load() >= shared_->options.max_connections) {
            ++shared_->http.refused;
            boost::system::error_code ignored;
            socket.close(ignored);
            return;
          }
          std::make_shared<PageConnection>(std::move(socket), shared_, browsers_)->start();
        },
        &shared_->http.refused);
    pump();
    send_status();
    thread_ = run_io_thread(io_, "sb-viewer", shared_->http.refused);
    return Ok{};
  }

  std::uint16_t port() const noexcept override { return listener_.port(); }

  std::string url() const override {
    std::string host = shared_->options.host;
    boost::system::error_code ec;
    const auto a = asio::ip::make_address(host, ec);
    if (!ec && a.is_unspecified()) host = a.is_v6() ? "::1" : "127.0.0.1";
    if (host.find(':') != std::string::npos) host = "[" + host + "]";
    return "http://" + host + ":" + std::to_string(port()) + "/";
  }

  ViewServerStats stats() const noexcept override {
    const Shared& s = *shared_;
    return {s.browsers.load(), s.browsers_seen.load(), s.http.requests.load(), s.http.refused.load(),
            s.ticks_in.load(), s.ticks_sent.load(), s.ticks_dropped.load(), s.stalled.load()};
  }

  void stop() noexcept override {
    if (stopped_.exchange(true)) return;
    io_.stop();
    if (thread_.joinable()) thread_.join();
    // The thread has ended: nothing else touches the sockets now.
    listener_.close();
    for (auto& b : browsers_) b->close();
    browsers_.clear();
  }

 private:
  // Re-armed first, so that a hook that throws (counted by run_io_thread) stops nothing.
  void pump() {
    pump_timer_.expires_after(kPumpPeriod);
    pump_timer_.async_wait([this](boost::system::error_code ec) {
      if (!ec) pump();
    });
    while (feed_->pop(tick_)) {
      ++shared_->ticks_in;
      if (browsers_.empty()) continue;
      const auto text = std::make_shared<const std::string>(view_tick_json(tick_));
      for (const auto& b : Browsers(browsers_)) b->deliver(text, true);
    }
  }

  void send_status() {
    status_timer_.expires_after(shared_->options.status_every);
    status_timer_.async_wait([this](boost::system::error_code ec) {
      if (!ec) send_status();
    });
    if (browsers_.empty()) return;
    const auto now = Clock::now();
    for (const auto& b : Browsers(browsers_)) b->check_stalled(now);
    auto [status, text] = shared_->hooks.status ? shared_->hooks.status()
                                                : std::pair<nlohmann::json, std::string>{};
    const int n = static_cast<int>(browsers_.size());
    for (const auto& b : Browsers(browsers_))
      b->deliver(std::make_shared<const std::string>(view_status_json(status, text, b->counts(n))), false);
  }

  std::shared_ptr<Shared> shared_;
  std::shared_ptr<ViewFeed> feed_;
  ViewTick tick_;
  asio::io_context io_{1};
  TcpListener listener_{io_};
  asio::steady_timer pump_timer_{io_};
  asio::steady_timer status_timer_{io_};
  Browsers browsers_;  // the server's thread only
  std::atomic<bool> stopped_{false};
  std::thread thread_;  // last: runs once the rest is built
};

}  // namespace

bool allowed_view_host(std::string_view header, std::string_view listen_host) {
  const auto name = host_name(header);
  if (!name) return false;
  boost::system::error_code ec;
  if (!iequals(*name, "localhost")) {
    asio::ip::make_address(std::string(*name), ec);
    if (ec) return false;  // a DNS name: what a rebinding attack sends
  }
  return !is_loopback_name(listen_host) || is_loopback_name(*name);
}

bool allowed_view_origin(std::string_view origin, std::string_view host_header) {
  if (origin.empty()) return true;
  for (const std::string_view scheme : {"http://", "https://"})
    if (origin.size() == scheme.size() + host_header.size() && iequals(origin.substr(0, scheme.size()), scheme) &&
        iequals(origin.substr(scheme.size()), host_header))
      return true;
  return false;
}

Result<std::unique_ptr<ViewServer>> ViewServer::start(const ViewServerOptions& options,
                                                      std::shared_ptr<ViewFeed> feed,
                                                      ViewServerHooks hooks) {
  auto server = std::make_unique<Server>(options, std::move(feed), std::move(hooks));
  if (Status listening = server->listen(); !listening) return listening.error();
  return std::unique_ptr<ViewServer>(std::move(server));
}

}  // namespace sparsebody

#include "viewer/view_server.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <thread>

#include "core/http_connection.hpp"
#include "core/tcp_listener.hpp"
#include "viewer/browser_socket.hpp"
#include "viewer/view_access.hpp"
#include "viewer/view_server_state.hpp"
#include "viewer/web_root.hpp"

namespace sparsebody {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

constexpr auto kPumpPeriod = std::chrono::milliseconds(5);

// One HTTP connection: the page's files, or the upgrade to the stream.
class PageConnection : public HttpConnection<PageConnection> {
 public:
  PageConnection(tcp::socket socket, std::shared_ptr<ViewServerState> state, Browsers& browsers)
      : HttpConnection(std::move(socket), state->http, {}), state_(std::move(state)), browsers_(browsers) {}

  void handle(HttpRequest&& req) {
    const std::string_view host(req[http::field::host].data(), req[http::field::host].size());
    if (!allowed_view_host(host, state_->options.host))
      return refuse(req, http::status::forbidden,
                    "this server answers only requests to its IP address or localhost\n");
    const std::string_view target(req.target().data(), req.target().size());
    const std::string_view path = target.substr(0, target.find('?'));
    if (websocket::is_upgrade(req)) {
      if (path != "/stream") return refuse(req, http::status::not_found, "the stream is /stream\n");
      const std::string_view origin(req[http::field::origin].data(), req[http::field::origin].size());
      if (!allowed_view_origin(origin, host))
        return refuse(req, http::status::forbidden, "only the viewer's own page may open the stream\n");
      if (state_->browsers.load() >= state_->options.max_browsers)
        return refuse(req, http::status::service_unavailable,
                      "too many browsers watch already; close one and reload\n");
      std::make_shared<BrowserSocket>(release_stream(), state_, browsers_)->start(std::move(req));
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      auto res = http_text_response(req, http::status::method_not_allowed, "only GET and HEAD\n");
      res.set(http::field::allow, "GET, HEAD");
      ++counters().refused;
      return send(std::move(res));
    }
    const auto file = resolve_web_file(state_->options.root, path);
    std::error_code fec;
    if (!file || !std::filesystem::is_regular_file(*file, fec))
      return send(http_text_response(req, http::status::not_found, "not found\n"));
    const std::string_view type = web_content_type(*file);
    const auto headers = [&](auto& res) {
      res.set(http::field::server, "sparsebody");
      res.set(http::field::content_type, beast::string_view(type.data(), type.size()));
      res.set(http::field::cache_control, "no-cache");
      res.set("X-Content-Type-Options", "nosniff");
      // No other site may frame the page (and trick a click on Calibrate): the Origin
      // check cannot tell a framed page from the real one.
      res.set("X-Frame-Options", "DENY");
      res.set("Content-Security-Policy", "frame-ancestors 'none'");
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

  std::shared_ptr<ViewServerState> state_;
  Browsers& browsers_;
};

class Server final : public ViewServer {
 public:
  Server(const ViewServerOptions& options, std::shared_ptr<ViewFeed> feed, ViewServerHooks hooks)
      : state_(std::make_shared<ViewServerState>()), feed_(std::move(feed)) {
    state_->options = options;
    state_->hooks = std::move(hooks);
  }
  ~Server() override { stop(); }

  Status listen() {
    const ViewServerOptions& o = state_->options;
    if (Status s = listener_.listen({o.host, o.port, false, "the web viewer", "[viewer] port"}); !s) return s;
    listener_.accept(
        [this](tcp::socket socket) {
          if (state_->http.connections.load() + state_->browsers.load() >= state_->options.max_connections) {
            ++state_->http.refused;
            boost::system::error_code ignored;
            socket.close(ignored);
            return;
          }
          std::make_shared<PageConnection>(std::move(socket), state_, browsers_)->start();
        },
        &state_->http.refused);
    pump();
    send_status();
    thread_ = run_io_thread(io_, "sb-viewer", state_->http.refused);
    return Ok{};
  }

  std::uint16_t port() const noexcept override { return listener_.port(); }

  std::string url() const override {
    std::string host = state_->options.host;
    boost::system::error_code ec;
    const auto a = asio::ip::make_address(host, ec);
    if (!ec && a.is_unspecified()) host = a.is_v6() ? "::1" : "127.0.0.1";
    if (host.find(':') != std::string::npos) host = "[" + host + "]";
    return "http://" + host + ":" + std::to_string(port()) + "/";
  }

  ViewServerStats stats() const noexcept override {
    const ViewServerState& s = *state_;
    return {s.browsers.load(),      s.browsers_seen.load(), s.http.requests.load(), s.http.refused.load(),
            s.ticks_in.load(),      s.ticks_sent.load(),    s.ticks_dropped.load(), s.stalled.load(),
            s.queued.load()};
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
      ++state_->ticks_in;
      if (browsers_.empty()) continue;
      const auto text = std::make_shared<const std::string>(view_tick_json(tick_));
      for (const auto& b : Browsers(browsers_)) b->deliver(text, BrowserSocket::Kind::tick);
    }
  }

  void send_status() {
    status_timer_.expires_after(state_->options.status_every);
    status_timer_.async_wait([this](boost::system::error_code ec) {
      if (!ec) send_status();
    });
    if (browsers_.empty()) return;
    const auto now = BrowserSocket::Clock::now();
    for (const auto& b : Browsers(browsers_)) b->check_stalled(now);
    auto [status, text] = state_->hooks.status ? state_->hooks.status()
                                               : std::pair<nlohmann::json, std::string>{};
    const int n = static_cast<int>(browsers_.size());
    for (const auto& b : Browsers(browsers_))
      b->deliver(std::make_shared<const std::string>(view_status_json(status, text, b->counts(n))),
                 BrowserSocket::Kind::status);
  }

  std::shared_ptr<ViewServerState> state_;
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

Result<std::unique_ptr<ViewServer>> ViewServer::start(const ViewServerOptions& options,
                                                      std::shared_ptr<ViewFeed> feed,
                                                      ViewServerHooks hooks) {
  auto server = std::make_unique<Server>(options, std::move(feed), std::move(hooks));
  if (Status listening = server->listen(); !listening) return listening.error();
  return std::unique_ptr<ViewServer>(std::move(server));
}

}  // namespace sparsebody

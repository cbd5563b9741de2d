#include "viewer/browser_socket.hpp"

#include <algorithm>

namespace sparsebody {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

constexpr std::size_t kMaxPageMessageBytes = 4096;  // the page sends {"type":"calibrate"}
constexpr auto kCalibrateEvery = std::chrono::seconds(1);

}  // namespace

BrowserSocket::BrowserSocket(beast::tcp_stream stream, std::shared_ptr<ViewServerState> state, Browsers& all)
    : ws_(std::move(stream)), state_(std::move(state)), all_(all) {
  ++state_->browsers;
}

BrowserSocket::~BrowserSocket() {
  state_->queued -= static_cast<std::int64_t>(queue_.size());
  --state_->browsers;
}

void BrowserSocket::start(HttpRequest request) {
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(http::field::server, "sparsebody"); }));
  ws_.read_message_max(kMaxPageMessageBytes);
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
}

void BrowserSocket::on_accept(beast::error_code ec) {
  if (ec) {
    ++state_->http.refused;
    return;
  }
  ++state_->browsers_seen;
  all_.push_back(shared_from_this());
  ViewHello hello = state_->hooks.hello ? state_->hooks.hello() : ViewHello{};
  hello.can_calibrate = hello.can_calibrate && static_cast<bool>(state_->hooks.calibrate);
  deliver(std::make_shared<const std::string>(view_hello_json(hello)), Kind::reply);
  read();
}

void BrowserSocket::deliver(std::shared_ptr<const std::string> text, Kind kind) {
  if (done_) return;
  // What is being written stays; of the rest, the oldest tick gives way to a new one when
  // the queue is full, and a newer status replaces a waiting one. Replies (the hello, and
  // calibration answers at most once a second) are few: a browser that takes nothing is
  // closed after stalled_after.
  const auto waiting = queue_.begin() + (writing_ ? 1 : 0);
  if (kind == Kind::tick && queued_ticks_ >= state_->options.max_queued_ticks) {
    const auto oldest = std::find_if(waiting, queue_.end(), [](const Item& i) { return i.kind == Kind::tick; });
    if (oldest != queue_.end()) {
      erase(oldest);
      ++dropped_;
      ++state_->ticks_dropped;
    }
  } else if (kind == Kind::status) {
    const auto older = std::find_if(waiting, queue_.end(), [](const Item& i) { return i.kind == Kind::status; });
    if (older != queue_.end()) {
      older->text = std::move(text);
      return;
    }
  }
  queue_.push_back({std::move(text), kind});
  ++state_->queued;
  queued_ticks_ += kind == Kind::tick;
  write_next();
}

void BrowserSocket::erase(std::deque<Item>::iterator at) {
  queued_ticks_ -= at->kind == Kind::tick;
  --state_->queued;
  queue_.erase(at);
}

void BrowserSocket::check_stalled(Clock::time_point now) {
  if (done_ || !writing_ || now - write_started_ < state_->options.stalled_after) return;
  ++state_->stalled;
  close();
}

void BrowserSocket::close() {
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

void BrowserSocket::read() {
  ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
}

void BrowserSocket::on_read(beast::error_code ec) {
  if (ec) return finish();  // closed, too large, a protocol error
  const std::string text = beast::buffers_to_string(in_.data());
  in_.consume(in_.size());
  read();  // re-armed first: a hook that throws (counted by run_io_thread) stops no reading
  if (parse_view_request(text) == "calibrate")
    answer_calibrate();
  else
    ++state_->http.refused;
}

void BrowserSocket::answer_calibrate() {
  const auto now = Clock::now();
  std::pair<bool, std::string> answer;
  if (!state_->hooks.calibrate) {
    answer = {false, "this viewer plays a file: there is nothing to calibrate"};
  } else if (last_calibrate_ != Clock::time_point{} && now - last_calibrate_ < kCalibrateEvery) {
    answer = {false, "a calibration was started a moment ago; press again in a second to restart it"};
  } else {
    last_calibrate_ = now;
    answer = state_->hooks.calibrate();
  }
  deliver(std::make_shared<const std::string>(view_calibration_json(answer.first, answer.second)), Kind::reply);
}

void BrowserSocket::write_next() {
  if (writing_ || queue_.empty() || done_) return;
  writing_ = true;
  write_started_ = Clock::now();
  ws_.text(true);
  ws_.async_write(asio::buffer(*queue_.front().text),
                  [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_write(ec); });
}

void BrowserSocket::on_write(beast::error_code ec) {
  writing_ = false;
  if (done_) return;
  if (ec) return finish();
  if (queue_.front().kind == Kind::tick) {
    ++sent_;
    ++state_->ticks_sent;
  }
  erase(queue_.begin());
  write_next();
}

void BrowserSocket::finish() {
  if (done_) return;
  done_ = true;
  // The message being written stays alive until its write completes (Beast holds a view of it).
  while (queue_.size() > (writing_ ? 1u : 0u)) erase(queue_.end() - 1);
  close();
  const auto me = std::find(all_.begin(), all_.end(), shared_from_this());
  if (me != all_.end()) all_.erase(me);
}

}  // namespace sparsebody

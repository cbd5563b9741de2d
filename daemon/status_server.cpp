#include "daemon/status_server.hpp"

#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/streambuf.hpp>
#include <boost/asio/write.hpp>
#include <filesystem>
#include <istream>

namespace sparsebody {

namespace asio = boost::asio;
using asio::local::stream_protocol;

namespace {

constexpr std::size_t kMaxRequestBytes = 256;
constexpr auto kClientTimeout = std::chrono::seconds(2);

// One client: a line in (bounded in size and time), a reply out, then closed.
class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(stream_protocol::socket socket, const StatusServer::Handler& handler)
      : socket_(std::move(socket)), timer_(socket_.get_executor()), handler_(handler),
        input_(kMaxRequestBytes) {}

  void run() {
    auto self = shared_from_this();
    timer_.expires_after(kClientTimeout);
    timer_.async_wait([self](boost::system::error_code ec) {
      if (!ec) self->socket_.close();
    });
    asio::async_read_until(socket_, input_, '\n',
                           [self](boost::system::error_code ec, std::size_t) {
                             if (ec) {
                               self->timer_.cancel();
                               return;
                             }
                             std::istream in(&self->input_);
                             std::string line;
                             std::getline(in, line);
                             self->reply_ = self->handler_(line) + "\n";
                             asio::async_write(self->socket_, asio::buffer(self->reply_),
                                               [self](boost::system::error_code, std::size_t) {
                                                 self->timer_.cancel();
                                                 self->socket_.close();
                                               });
                           });
  }

 private:
  stream_protocol::socket socket_;
  asio::steady_timer timer_;
  const StatusServer::Handler& handler_;
  asio::streambuf input_;
  std::string reply_;
};

}  // namespace

struct StatusServer::Impl {
  asio::io_context io;
  stream_protocol::acceptor acceptor{io};
  Handler handler;

  void accept() {
    acceptor.async_accept([this](boost::system::error_code ec, stream_protocol::socket s) {
      if (ec == asio::error::operation_aborted) return;
      if (!ec) std::make_shared<Connection>(std::move(s), handler)->run();
      accept();
    });
  }
};

StatusServer::StatusServer(std::unique_ptr<Impl> impl, std::string path)
    : impl_(std::move(impl)), path_(std::move(path)) {
  thread_ = std::thread([this] { impl_->io.run(); });
}

StatusServer::~StatusServer() {
  impl_->io.stop();
  if (thread_.joinable()) thread_.join();
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

Result<std::unique_ptr<StatusServer>> StatusServer::start(const std::string& path,
                                                          Handler handler) {
  std::error_code fs;
  const auto folder = std::filesystem::path(path).parent_path();
  if (!folder.empty()) std::filesystem::create_directories(folder, fs);
  if (fs)
    return Error{"status socket " + path + ": cannot create its folder: " + fs.message() +
                 "; set [daemon] status_socket to a writable place"};
  // In a shared folder (the /tmp fallback) another user could have made it first, to own
  // our socket: the folder must be a real directory of ours or root's.
  struct stat st {};
  if (!folder.empty() &&
      (::lstat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) ||
       (st.st_uid != ::geteuid() && st.st_uid != 0)))
    return Error{"status socket " + path + ": its folder " + folder.string() +
                 " is not a directory owned by this user; remove it or set [daemon] status_socket"};
  // A socket file left by a daemon that did not stop cleanly; a live one answers.
  if (std::filesystem::is_socket(path, fs)) {
    if (query_status(path, "status")) {
      return Error{"status socket " + path + " is in use: another sparsebodyd is running; "
                   "stop it or give this one another [daemon] status_socket"};
    }
    std::filesystem::remove(path, fs);
  }
  auto impl = std::make_unique<Impl>();
  impl->handler = std::move(handler);
  boost::system::error_code ec;
  impl->acceptor.open(stream_protocol(), ec);
  if (!ec) impl->acceptor.bind(stream_protocol::endpoint(path), ec);
  if (!ec) impl->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    return Error{"status socket " + path + ": " + ec.message() +
                 "; set [daemon] status_socket to a writable place"};
  ::chmod(path.c_str(), 0666);
  impl->accept();
  return std::unique_ptr<StatusServer>(new StatusServer(std::move(impl), path));
}

Result<std::string> query_status(const std::string& path, std::string_view request) {
  asio::io_context io;
  stream_protocol::socket socket(io);
  boost::system::error_code ec;
  socket.connect(stream_protocol::endpoint(path), ec);
  if (ec)
    return Error{"cannot reach sparsebodyd at " + path + ": " + ec.message() +
                 "; is it running (systemctl status sparsebodyd), and is this its socket "
                 "(--socket)?"};
  // A daemon that accepted but hangs must not hang its client.
  const timeval timeout{5, 0};
  ::setsockopt(socket.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  ::setsockopt(socket.native_handle(), SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  std::string line = std::string(request) + "\n";
  asio::write(socket, asio::buffer(line), ec);
  std::string reply;
  if (!ec) asio::read_until(socket, asio::dynamic_buffer(reply), '\n', ec);
  if (ec && reply.empty())
    return Error{"sparsebodyd at " + path + " did not answer: " + ec.message()};
  if (const auto nl = reply.find('\n'); nl != std::string::npos) reply.resize(nl);
  return reply;
}

}  // namespace sparsebody

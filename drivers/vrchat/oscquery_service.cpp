#include "drivers/vrchat/oscquery_service.hpp"

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

namespace sparsebody {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxRequestBytes = 8192;
constexpr auto kRequestTimeout = std::chrono::seconds(5);
constexpr int kMaxConnections = 32;

// The address tree: a container per path segment, a method at each leaf.
struct TreeNode {
  std::string full_path;
  const OscQueryMethod* method = nullptr;
  std::map<std::string, TreeNode> children;
};

TreeNode build_tree(const std::vector<OscQueryMethod>& methods) {
  TreeNode root;
  root.full_path = "/";
  for (const OscQueryMethod& m : methods) {
    TreeNode* node = &root;
    std::size_t start = 1;
    while (start < m.path.size()) {
      std::size_t end = m.path.find('/', start);
      if (end == std::string::npos) end = m.path.size();
      const std::string segment = m.path.substr(start, end - start);
      if (!segment.empty()) {
        TreeNode& child = node->children[segment];
        child.full_path = m.path.substr(0, end);
        node = &child;
      }
      start = end + 1;
    }
    node->method = &m;
  }
  return root;
}

json node_json(const TreeNode& n) {
  json j;
  j["FULL_PATH"] = n.full_path;
  if (n.method != nullptr) {
    j["TYPE"] = n.method->type;
    j["ACCESS"] = 2;  // written by the client
    if (!n.method->description.empty()) j["DESCRIPTION"] = n.method->description;
  } else {
    j["ACCESS"] = 0;
    if (n.full_path == "/") j["DESCRIPTION"] = "root node";
  }
  if (!n.children.empty()) {
    json contents = json::object();
    for (const auto& [name, child] : n.children) contents[name] = node_json(child);
    j["CONTENTS"] = std::move(contents);
  }
  return j;
}

const TreeNode* find_node(const TreeNode& root, std::string path) {
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  if (path.empty() || path == "/") return &root;
  if (path.front() != '/') return nullptr;
  const TreeNode* node = &root;
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    const auto child = node->children.find(path.substr(start, end - start));
    if (child == node->children.end()) return nullptr;
    node = &child->second;
    start = end + 1;
  }
  return node;
}

struct Shared {
  OscQueryOptions options;
  TreeNode tree;
  std::atomic<std::uint64_t> requests{0}, not_found{0}, refused{0}, host_info{0};
  std::atomic<int> connections{0};
};

using Request = http::request<http::empty_body>;
using Response = http::response<http::string_body>;

Response answer(Shared& s, const Request& req, const std::string& local_ip) {
  Response res;
  res.version(req.version());
  res.keep_alive(req.keep_alive());
  res.set(http::field::server, "sparsebody");
  const auto body = [&](http::status status, std::string text, std::string_view type) {
    res.result(status);
    res.set(http::field::content_type, beast::string_view(type.data(), type.size()));
    res.content_length(text.size());
    if (req.method() != http::verb::head) res.body() = std::move(text);
  };
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    ++s.refused;
    res.set(http::field::allow, "GET, HEAD");
    body(http::status::method_not_allowed, "only GET and HEAD\n", "text/plain");
    return res;
  }
  const std::string_view target(req.target().data(), req.target().size());
  const std::size_t q = target.find('?');
  const std::string path(target.substr(0, q));
  const std::string query(q == std::string_view::npos ? std::string_view() : target.substr(q + 1));
  if (query == "HOST_INFO") {
    ++s.host_info;
    body(http::status::ok, oscquery_host_info_json(s.options, local_ip), "application/json");
    return res;
  }
  const TreeNode* node = find_node(s.tree, path);
  if (node == nullptr) {
    ++s.not_found;
    body(http::status::not_found, "no such OSC node\n", "text/plain");
    return res;
  }
  json j = node_json(*node);
  if (query.empty()) {
    body(http::status::ok, j.dump(), "application/json");
  } else if (j.contains(query)) {  // one attribute: {"TYPE": "ffffff"}
    body(http::status::ok, json{{query, j[query]}}.dump(), "application/json");
  } else {  // an attribute the node does not have (the proposal's 204)
    res.result(http::status::no_content);
    res.content_length(0);
  }
  return res;
}

class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(tcp::socket socket, std::shared_ptr<Shared> shared)
      : stream_(std::move(socket)), shared_(std::move(shared)) {
    ++shared_->connections;
  }
  ~Connection() { --shared_->connections; }

  void read() {
    parser_.emplace();
    parser_->header_limit(kMaxRequestBytes);
    stream_.expires_after(kRequestTimeout);
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream) return close();
    if (ec) {  // malformed, too large, a body, too slow
      ++shared_->refused;
      return close();
    }
    beast::error_code ignored;
    const std::string local_ip = stream_.socket().local_endpoint(ignored).address().to_string();
    response_ = answer(*shared_, parser_->get(), local_ip);
    ++shared_->requests;
    stream_.expires_after(kRequestTimeout);
    http::async_write(stream_, response_,
                      [self = shared_from_this()](beast::error_code e, std::size_t) {
                        if (e || !self->response_.keep_alive()) return self->close();
                        self->read();
                      });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.socket().close(ignored);
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_{kMaxRequestBytes};
  std::optional<http::request_parser<http::empty_body>> parser_;
  Response response_;
  std::shared_ptr<Shared> shared_;
};

class Service final : public OscQueryService {
 public:
  explicit Service(const OscQueryOptions& o) : shared_(std::make_shared<Shared>()), acceptor_(io_) {
    shared_->options = o;
    shared_->tree = build_tree(shared_->options.methods);
  }

  ~Service() override {
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }

  Status listen() {
    const OscQueryOptions& o = shared_->options;
    const std::string named = o.host + ":" + std::to_string(o.port);
    boost::system::error_code ec;
    tcp::resolver resolver(io_);
    const auto found =
        resolver.resolve(o.host, std::to_string(o.port),
                         tcp::resolver::passive | tcp::resolver::numeric_service, ec);
    if (ec || found.empty())
      return Error{"cannot serve OSCQuery on " + named + ": " +
                   (ec ? ec.message() : std::string("no address")) +
                   "; give an IP address of this machine (127.0.0.1, 0.0.0.0)"};
    // As the OSC port does (drivers/live/udp_listener): IPv4 where the name has both, so
    // that HOST_INFO's address and this one agree.
    tcp::endpoint where = found.begin()->endpoint();
    for (const auto& e : found)
      if (e.endpoint().address().is_v4()) {
        where = e.endpoint();
        break;
      }
    const auto fail = [&](std::string_view what) -> Error {
      return Error{"cannot " + std::string(what) + " for OSCQuery on " + named + ": " +
                   ec.message() +
                   (ec.value() == EADDRINUSE ? "; another program serves there: choose another "
                                               "http_port, or 0 for any free one"
                                             : "")};
    };
    if (acceptor_.open(where.protocol(), ec); ec) return fail("open a TCP socket");
    // As the OSC port: a reload starts the next session before it stops this one.
    using reuse_port = asio::detail::socket_option::boolean<SOL_SOCKET, SO_REUSEPORT>;
    if (acceptor_.set_option(tcp::acceptor::reuse_address(true), ec); ec)
      return fail("set SO_REUSEADDR");
    if (acceptor_.set_option(reuse_port(true), ec); ec) return fail("set SO_REUSEPORT");
    if (acceptor_.bind(where, ec); ec) return fail("listen");
    if (acceptor_.listen(asio::socket_base::max_listen_connections, ec); ec) return fail("listen");
    port_ = acceptor_.local_endpoint(ec).port();
    accept();
    thread_ = std::thread([this] {
      // A handler that throws (memory running out) costs that request, not the daemon.
      for (;;) {
        try {
          io_.run();
          return;
        } catch (const std::exception&) {
          ++shared_->refused;
        }
      }
    });
    return Ok{};
  }

  std::uint16_t port() const noexcept override { return port_; }

  OscQueryStats stats() const noexcept override {
    return {shared_->requests.load(), shared_->not_found.load(), shared_->refused.load(),
            shared_->host_info.load()};
  }

 private:
  void accept() {
    acceptor_.async_accept([this](boost::system::error_code ec, tcp::socket socket) {
      if (ec == asio::error::operation_aborted) return;
      if (ec) {  // out of file descriptors, say: try again shortly rather than spin
        ++shared_->refused;
        retry_.expires_after(std::chrono::milliseconds(100));
        retry_.async_wait([this](boost::system::error_code e) {
          if (!e) accept();
        });
        return;
      }
      if (shared_->connections.load() >= kMaxConnections) {
        ++shared_->refused;
        socket.close(ec);
      } else {
        std::make_shared<Connection>(std::move(socket), shared_)->read();
      }
      accept();
    });
  }

  std::shared_ptr<Shared> shared_;
  asio::io_context io_{1};
  tcp::acceptor acceptor_;
  asio::steady_timer retry_{io_};
  std::uint16_t port_ = 0;
  std::thread thread_;  // last: runs once the rest is built
};

}  // namespace

std::string oscquery_node_json(const std::vector<OscQueryMethod>& methods,
                               const std::string& path) {
  const TreeNode tree = build_tree(methods);
  const TreeNode* node = find_node(tree, path);
  return node == nullptr ? std::string() : node_json(*node).dump();
}

std::string oscquery_host_info_json(const OscQueryOptions& o, const std::string& osc_ip) {
  json j;
  j["NAME"] = o.name;
  // The attributes this server's nodes carry.
  j["EXTENSIONS"] = {{"ACCESS", true}, {"CLIPMODE", false}, {"DESCRIPTION", true},
                     {"RANGE", false}, {"TYPE", true},      {"VALUE", false}};
  j["OSC_IP"] = o.osc_ip.empty() ? osc_ip : o.osc_ip;
  j["OSC_PORT"] = o.osc_port;
  j["OSC_TRANSPORT"] = "UDP";
  return j.dump();
}

Result<std::unique_ptr<OscQueryService>> OscQueryService::start(const OscQueryOptions& options) {
  auto service = std::make_unique<Service>(options);
  if (Status listening = service->listen(); !listening) return listening.error();
  return std::unique_ptr<OscQueryService>(std::move(service));
}

}  // namespace sparsebody

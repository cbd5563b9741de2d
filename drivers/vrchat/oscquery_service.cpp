#include "drivers/vrchat/oscquery_service.hpp"

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/http_connection.hpp"
#include "core/tcp_listener.hpp"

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
  HttpCounters http;
  std::atomic<std::uint64_t> not_found{0}, host_info{0};
};

using Response = http::response<http::string_body>;

Response answer(Shared& s, const HttpRequest& req, const std::string& local_ip) {
  const auto body = [&](http::status status, std::string_view text, std::string_view type) {
    return http_text_response(req, status, text, type);
  };
  if (req.method() != http::verb::get && req.method() != http::verb::head) {
    ++s.http.refused;
    Response res = body(http::status::method_not_allowed, "only GET and HEAD\n", "text/plain");
    res.set(http::field::allow, "GET, HEAD");
    return res;
  }
  const std::string_view target(req.target().data(), req.target().size());
  const std::size_t q = target.find('?');
  const std::string path(target.substr(0, q));
  const std::string query(q == std::string_view::npos ? std::string_view() : target.substr(q + 1));
  if (query == "HOST_INFO") {
    ++s.host_info;
    return body(http::status::ok, oscquery_host_info_json(s.options, local_ip), "application/json");
  }
  const TreeNode* node = find_node(s.tree, path);
  if (node == nullptr) {
    ++s.not_found;
    return body(http::status::not_found, "no such OSC node\n", "text/plain");
  }
  json j = node_json(*node);
  if (query.empty()) return body(http::status::ok, j.dump(), "application/json");
  if (j.contains(query))  // one attribute: {"TYPE": "ffffff"}
    return body(http::status::ok, json{{query, j[query]}}.dump(), "application/json");
  // An attribute the node does not have (the proposal's 204).
  Response res = body(http::status::no_content, "", "text/plain");
  res.content_length(0);
  return res;
}

class Connection : public HttpConnection<Connection> {
 public:
  Connection(tcp::socket socket, std::shared_ptr<Shared> shared)
      : HttpConnection(std::move(socket), shared->http, {kMaxRequestBytes, kRequestTimeout}),
        shared_(std::move(shared)) {}

  void handle(HttpRequest&& request) {
    beast::error_code ignored;
    const std::string local_ip = stream().socket().local_endpoint(ignored).address().to_string();
    send(answer(*shared_, request, local_ip));
  }

 private:
  std::shared_ptr<Shared> shared_;  // outlives every connection's counters
};

class Service final : public OscQueryService {
 public:
  explicit Service(const OscQueryOptions& o) : shared_(std::make_shared<Shared>()) {
    shared_->options = o;
    shared_->tree = build_tree(shared_->options.methods);
  }

  ~Service() override {
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }

  Status listen() {
    const OscQueryOptions& o = shared_->options;
    // As the OSC port: a reload starts the next session before it stops this one.
    if (Status s = listener_.listen({o.host, o.port, true, "OSCQuery", "http_port"}); !s) return s;
    listener_.accept(
        [this](tcp::socket socket) {
          if (shared_->http.connections.load() >= kMaxConnections) {
            ++shared_->http.refused;
            boost::system::error_code ignored;
            socket.close(ignored);
            return;
          }
          std::make_shared<Connection>(std::move(socket), shared_)->start();
        },
        &shared_->http.refused);
    thread_ = run_io_thread(io_, "sb-oscquery", shared_->http.refused);
    return Ok{};
  }

  std::uint16_t port() const noexcept override { return listener_.port(); }

  OscQueryStats stats() const noexcept override {
    return {shared_->http.requests.load(), shared_->not_found.load(), shared_->http.refused.load(),
            shared_->host_info.load()};
  }

 private:
  std::shared_ptr<Shared> shared_;
  asio::io_context io_{1};
  TcpListener listener_{io_};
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

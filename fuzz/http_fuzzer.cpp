// What the daemon's HTTP servers (the OSCQuery service, the web viewer) do with a request
// from any local process: Beast's parser with the servers' limits (core/http_connection.hpp:
// 8 KiB of header, no body), then our checks on what it yields: the Host and Origin rules
// (viewer/view_access.hpp), the path to a page file (viewer/web_root.hpp), the OSC node
// lookup (drivers/vrchat/oscquery_service.hpp); and the page's WebSocket messages
// (viewer/view_messages.hpp).
#include <boost/beast/http.hpp>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "drivers/vrchat/oscquery_service.hpp"
#include "viewer/view_access.hpp"
#include "viewer/view_messages.hpp"
#include "viewer/web_root.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sparsebody;
  namespace http = boost::beast::http;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)parse_view_request(text);

  http::request_parser<http::empty_body> parser;
  parser.header_limit(8192);
  parser.eager(true);
  boost::beast::error_code ec;
  parser.put(boost::asio::buffer(data, size), ec);
  if (ec || !parser.is_done()) return 0;
  const auto& req = parser.get();
  const std::string_view host(req[http::field::host].data(), req[http::field::host].size());
  const std::string_view origin(req[http::field::origin].data(), req[http::field::origin].size());
  (void)allowed_view_host(host, "127.0.0.1");
  (void)allowed_view_host(host, "0.0.0.0");
  (void)allowed_view_origin(origin, host);
  const std::string_view target(req.target().data(), req.target().size());
  const std::string_view path = target.substr(0, target.find('?'));
  const std::filesystem::path root = "/srv/page";
  if (const auto file = resolve_web_file(root, path)) {
    // Never outside the page's folder.
    const std::string f = file->lexically_normal().string();
    if (f.rfind(root.string() + "/", 0) != 0 || f.find("/../") != std::string::npos) std::abort();
    (void)web_content_type(*file);
  }
  static const std::vector<OscQueryMethod> methods = {
      {"/tracking/vrsystem/head/pose", "ffffff", "the headset"},
      {"/tracking/vrsystem/leftwrist/pose", "ffffff", ""},
      {"/avatar/change", "s", ""}};
  (void)oscquery_node_json(methods, std::string(path));
  return 0;
}

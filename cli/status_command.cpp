#include <iostream>

#include "cli/command.hpp"
#include "daemon/paths.hpp"
#include "daemon/status_json.hpp"
#include "daemon/status_server.hpp"

namespace sparsebody::cli {
namespace {

struct StatusOptions {
  std::string socket;
  bool json = false;
};

int run_status(const StatusOptions& o) {
  const std::string path = o.socket.empty() ? find_status_socket() : o.socket;
  auto reply = query_status(path, "status");
  if (!reply) return fail("status", reply.error());
  const auto j = nlohmann::json::parse(reply.value(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.contains("error"))
    return fail("status", Error{"sparsebodyd at " + path + " sent an unexpected reply: " +
                                reply.value().substr(0, 200)});
  if (o.json)
    std::cout << j.dump(2) << "\n";
  else
    std::cout << format_status(j);
  return 0;
}

}  // namespace

void register_status(CLI::App& app, ExitStatus& status) {
  auto o = std::make_shared<StatusOptions>();
  CLI::App* cmd = app.add_subcommand(
      "status", "Ask the running sparsebodyd how it is doing: devices, rates, drops, latency, "
                "calibration, model, publishers");
  cmd->add_option("--socket", o->socket,
                  "The daemon's status socket (default: the service's, else your own)");
  cmd->add_flag("--json", o->json, "Print the daemon's JSON as is");
  cmd->callback([o, &status] { status.code = run_status(*o); });
}

}  // namespace sparsebody::cli

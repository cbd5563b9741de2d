// sparsebodyd: the full-body tracking daemon (daemon/service.hpp).
#include <CLI/CLI.hpp>

#include <iostream>

#include "daemon/config.hpp"
#include "daemon/service.hpp"
#include "sparsebody/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sparsebodyd: full-body tracking from a headset and two controllers, "
               "published over VMC, VRChat OSC, plain OSC and BVH"};
  std::string config = SPARSEBODY_DEFAULT_CONFIG;  // where `cmake --install` puts it
  std::string check;
  app.set_version_flag("--version", "sparsebodyd " SPARSEBODY_VERSION_STRING);
  app.add_option("-c,--config", config, "the TOML config (commented example: sparsebodyd.toml)");
  app.add_option("--check-config", check, "validate a config, print every mistake, and exit");
  CLI11_PARSE(app, argc, argv);
  if (!check.empty()) {
    const auto c = sparsebody::load_daemon_config(check);
    if (!c) {
      std::cerr << c.error().message << "\n";
      return 2;
    }
    std::cout << check << ": valid (" << c.value().sources.size() << " source(s), "
              << c.value().publishers.size() << " publisher(s))\n";
    return 0;
  }
  return sparsebody::run_service(config);
}

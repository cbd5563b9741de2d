// sparsebody: the command-line tool. One subcommand per file in this folder.
#include <CLI/CLI.hpp>

#include "cli/command.hpp"
#include "sparsebody/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"sparsebody: full-body tracking from a VR headset and two controllers"};
  app.set_version_flag("--version", "sparsebody " SPARSEBODY_VERSION_STRING);
  app.require_subcommand(1);
  sparsebody::cli::ExitStatus status;
  sparsebody::cli::register_sim(app, status);
  sparsebody::cli::register_convert(app, status);
  sparsebody::cli::register_demo(app, status);
  sparsebody::cli::register_skeletons(app, status);
  sparsebody::cli::register_features(app, status);
  sparsebody::cli::register_calibrate(app, status);
  sparsebody::cli::register_dataset(app, status);
  sparsebody::cli::register_model_info(app, status);
  sparsebody::cli::register_eval(app, status);
  sparsebody::cli::register_bench(app, status);
  sparsebody::cli::register_replay(app, status);
  sparsebody::cli::register_status(app, status);
  sparsebody::cli::register_decode(app, status);
  sparsebody::cli::register_record(app, status);
  sparsebody::cli::register_devices(app, status);
  sparsebody::cli::register_view(app, status);
  CLI11_PARSE(app, argc, argv);
  return status.code;
}

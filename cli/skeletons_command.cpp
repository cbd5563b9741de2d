#include <iostream>

#include "cli/command.hpp"
#include "mocap/naming_schemes.hpp"

namespace sparsebody::cli {

void register_skeletons(CLI::App& app, ExitStatus& status) {
  CLI::App* cmd = app.add_subcommand("skeletons", "List the BVH joint naming schemes understood");
  cmd->callback([&status] {
    for (const NamingScheme& s : naming_schemes()) {
      std::cout << s.name << ": " << s.description << "\n ";
      for (std::size_t j = 0; j < kJointCount; ++j)
        std::cout << " " << kJointNames[j] << "="
                  << (s.source_names[j].empty() ? "(filled)" : s.source_names[j]);
      std::cout << "\n";
    }
    status.code = 0;
  });
}

}  // namespace sparsebody::cli

#include <iostream>

#include "commands.h"

namespace nbv::cli {

void AddNotBuiltCommand(CLI::App& app, const std::string& name, const std::string& summary,
                        const std::string& tracked_by, int& status) {
  CLI::App* sub = app.add_subcommand(name, summary + " (not built yet)");
  sub->allow_extras();
  sub->callback([name, tracked_by, &status] {
    std::cerr << "nbv " << name << ": not built yet (" << tracked_by
              << "); nothing was done\n";
    status = 2;
  });
}

}  // namespace nbv::cli

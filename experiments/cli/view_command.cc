#include <iostream>

#include "commands.h"
#include "nbv/experiments/run_viewer.h"

namespace nbv::cli {

void AddViewCommand(CLI::App& app, int& status) {
  CLI::App* sub = app.add_subcommand(
      "view", "Write DIR/view.html: the run viewer (a run) or the index page (a sweep)");
  auto dir = std::make_shared<std::string>();
  sub->add_option("dir", *dir, "run directory (nbv run) or sweep directory (nbv sweep)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->callback([=, &status] {
    const std::string page = experiments::WriteView(*dir);
    std::cout << "nbv view: " << page << "\n";
    status = 0;
  });
}

}  // namespace nbv::cli

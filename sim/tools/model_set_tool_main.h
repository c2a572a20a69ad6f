#pragma once

#include <functional>
#include <string>

namespace nbv::sim::tools {

/// The main of every model-set generator (`TOOL OUTPUT_DIR`): creates OUTPUT_DIR and calls
/// `write(OUTPUT_DIR)`. Returns 0, 2 with the usage on bad arguments, or 1 with the error.
int RunModelSetTool(int argc, char** argv, const std::string& tool,
                    const std::string& example_dir,
                    const std::function<void(const std::string& dir)>& write);

/// Its second half, for a generator that reads arguments of its own first: creates `dir`
/// and calls `write(dir)`. Returns 0, or 1 with the error on standard error.
int WriteModelSet(const std::string& tool, const std::string& dir,
                  const std::function<void(const std::string& dir)>& write);

}  // namespace nbv::sim::tools

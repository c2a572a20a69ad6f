#include "model_set_tool_main.h"

#include <exception>
#include <filesystem>
#include <iostream>

namespace nbv::sim::tools {

int RunModelSetTool(int argc, char** argv, const std::string& tool,
                    const std::string& example_dir,
                    const std::function<void(const std::string& dir)>& write) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " OUTPUT_DIR (e.g. " << example_dir << ")\n";
    return 2;
  }
  return WriteModelSet(tool, argv[1], write);
}

int WriteModelSet(const std::string& tool, const std::string& dir,
                  const std::function<void(const std::string& dir)>& write) {
  try {
    std::filesystem::create_directories(dir);
    write(dir);
  } catch (const std::exception& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace nbv::sim::tools

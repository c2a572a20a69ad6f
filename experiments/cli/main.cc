// nbv: the testbed's command line. Each subcommand lives in its own *_command.cc.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"nbv — next-best-view active object recognition testbed"};
  app.require_subcommand(1);
  int status = 0;
  nbv::cli::AddDoctorCommand(app, status);
  nbv::cli::AddRenderCommand(app, status);
  nbv::cli::AddTrainCommand(app, status);
  nbv::cli::AddRunCommand(app, status);
  nbv::cli::AddSweepCommand(app, status);
  nbv::cli::AddFeaturesCommand(app, status);
  nbv::cli::AddCalibrateCommand(app, status);
  nbv::cli::AddViewCommand(app, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const cv::Exception& e) {
    // Each command catches OpenCV's errors where user input enters OpenCV; one that gets
    // here is told without OpenCV's source path.
    std::cerr << "nbv: error: OpenCV failed in " << e.func << ": " << e.err << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "nbv: error: " << e.what() << "\n";
    return 1;
  }
  return status;
}

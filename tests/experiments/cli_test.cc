#include <string>

#include <gtest/gtest.h>

#include "run_command.h"

namespace nbv {
namespace {

using test::RunCommand;

TEST(NbvCli, DoctorSucceedsAndReportsOffscreenGl) {
  const auto r = RunCommand(std::string(NBV_EXE) + " doctor");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Bullet"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("OpenCV"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("renderer"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("llvmpipe"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("libdc1394"), std::string::npos) << r.output;
}

TEST(NbvCli, NoSubcommandIsAnError) {
  const auto r = RunCommand(std::string(NBV_EXE));
  EXPECT_NE(r.exit_code, 0) << r.output;
}

TEST(NbvCli, UnknownSubcommandIsAnError) {
  const auto r = RunCommand(std::string(NBV_EXE) + " fly-to-the-moon");
  EXPECT_NE(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace nbv

namespace nbv {
namespace {

// Subcommands whose implementation has not landed. Remove a name here when its issue
// lands it (and add a test of what it does).
class NotBuiltSubcommand : public ::testing::TestWithParam<const char*> {};

TEST_P(NotBuiltSubcommand, ExitsTwoAndNeverClaimsSuccess) {
  const auto r = test::RunCommand(std::string(NBV_EXE) + " " + GetParam() + " some-arg --flag");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not built"), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(Cli, NotBuiltSubcommand,
                         ::testing::Values("render", "train", "run", "sweep"));

}  // namespace
}  // namespace nbv

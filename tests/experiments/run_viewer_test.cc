// Unit: the page writer of `nbv view` on small hand-written run directories — what it
// embeds, and the errors it gives for a run directory it cannot read.
#include "nbv/experiments/run_viewer.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace nbv::experiments {
namespace {
namespace fs = std::filesystem;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A two-model run of three frames, as the run directory writes it (fewer pose columns).
fs::path MakeRun(const std::string& name, const std::string& frames_csv) {
  const fs::path dir = fs::temp_directory_path() / ("nbv_view_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "frames.csv") << frames_csv;
  std::ofstream(dir / "decisions.csv")
      << "decision,frame,t,planner,ring_angle,entropy_bits,candidate,target_angle,camera_x,"
         "camera_y,camera_z,gain_bits,chosen\n"
      << "0,0,0,information_gain,0,1,0,0.5,0.9,0.4,0.3,0.2,1\n"
      << "0,0,0,information_gain,0,1,1,1.0,0.5,0.8,0.3,0.1,0\n";
  std::ofstream(dir / "summary.json")
      << "{\n  \"true_model\": \"a\",\n  \"p_true_final\": 0.75,\n  \"a_new_key\": null\n}\n";
  std::ofstream(dir / "config.yaml") << "ring:\n  radius_m: 1.5\n# </script> <!-- in a comment\n";
  return dir;
}

const char* kFrames =
    "frame,t,entropy_bits,features,robot_idle,p_a,matches_a,p_b,matches_b\n"
    "0,0,1,3,1,0.5,0,0.5,0\n"
    "1,0.2,0.9,4,0,0.6,2,0.4,1\n"
    "2,0.4,0.8,5,0,0.75,3,0.25,1\n";

TEST(RunViewer, WritesOnePageWithTheLibraryAndTheRunsData) {
  const fs::path run = MakeRun("ok", kFrames);
  const std::string page_path = WriteRunView(run.string());
  EXPECT_EQ(page_path, (run / "view.html").string());
  const std::string page = ReadFile(page_path);
  EXPECT_NE(page.find("plotly.js v"), std::string::npos);
  EXPECT_NE(page.find("\"plotly_version\":\""), std::string::npos);
  EXPECT_NE(page.find("\"models\":[\"a\",\"b\"]"), std::string::npos);
  EXPECT_NE(page.find("\"a_new_key\":null"), std::string::npos) << "summary.json as it is";
  EXPECT_NE(page.find("\"ring_radius_m\":1.5"), std::string::npos);
  EXPECT_NE(page.find("\"features\":null"), std::string::npos) << "no frames were kept";
  // The config's "</script>" cannot end the data element early.
  EXPECT_EQ(page.find("# </script>"), std::string::npos);
  EXPECT_EQ(page.find("{{DATA}}"), std::string::npos);
  EXPECT_EQ(page.find("{{LIBRARY}}"), std::string::npos);
}

TEST(RunViewer, ANonNumberNamesFileLineColumnAndValue) {
  std::string frames = kFrames;
  frames.replace(frames.find("0.6,2"), 3, "0.x");
  const fs::path run = MakeRun("bad_cell", frames);
  try {
    WriteRunView(run.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("frames.csv' line 3"), std::string::npos) << what;
    EXPECT_NE(what.find("'p_a'"), std::string::npos) << what;
    EXPECT_NE(what.find("'0.x'"), std::string::npos) << what;
  }
}

TEST(RunViewer, ARowOfTheWrongLengthIsAnError) {
  const fs::path run = MakeRun("short_row", std::string(kFrames) + "3,0.6,0.7\n");
  EXPECT_THROW(
      {
        try {
          WriteRunView(run.string());
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("line 5: 3 cells"), std::string::npos) << e.what();
          throw;
        }
      },
      std::runtime_error);
}

TEST(RunViewer, SummaryThatIsNotJsonNamesTheFile) {
  const fs::path run = MakeRun("bad_json", kFrames);
  std::ofstream(run / "summary.json") << "{\"true_model\": \"a\",";
  try {
    WriteRunView(run.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json': not valid JSON"), std::string::npos)
        << e.what();
  }
}

TEST(RunViewer, NeitherARunNorASweepIsAnError) {
  const fs::path dir = fs::temp_directory_path() / "nbv_view_empty";
  fs::remove_all(dir);
  fs::create_directories(dir);
  try {
    WriteView(dir.string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nbv_view_empty' is neither a run directory"),
              std::string::npos)
        << e.what();
  }
}

TEST(RunViewer, AMissingLibraryNamesItsPathAndPackage) {
  const fs::path run = MakeRun("no_library", kFrames);
  ViewOptions options;
  options.plotly_js = "/nonexistent/plotly.js";
  try {
    WriteRunView(run.string(), options);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/plotly.js' is missing (Debian package "
                                         "python3-plotly"),
              std::string::npos)
        << e.what();
  }
}

TEST(RunViewer, SweepIndexLinksEveryTrialPageAndSharesOneLibrary) {
  const fs::path sweep = fs::temp_directory_path() / "nbv_view_sweep";
  fs::remove_all(sweep);
  fs::create_directories(sweep / "trials");
  for (const char* id : {"a__greedy__s1", "b__greedy__s1"}) {
    const fs::path run = MakeRun(std::string("trial_") + id, kFrames);
    fs::copy(run, sweep / "trials" / id);
  }
  std::ofstream(sweep / "summary.csv")
      << "trial,planner,true_model,decisions_to_identify\n"
      << "a__greedy__s1,greedy,a,2\nb__greedy__s1,greedy,b,\n";
  const std::string index = ReadFile(WriteView(sweep.string()));
  EXPECT_NE(index.find("trials/a__greedy__s1/view.html"), std::string::npos);
  EXPECT_NE(index.find("trials/b__greedy__s1/view.html"), std::string::npos);
  const std::string trial = ReadFile(sweep / "trials" / "a__greedy__s1" / "view.html");
  const std::string version = PlotlyVersion(ReadFile(ViewOptions::DefaultPlotlyJs()), "plotly");
  EXPECT_TRUE(fs::exists(sweep / ("plotly-" + version + ".js")));
  EXPECT_NE(trial.find("<script src=\"../../plotly-" + version + ".js\">"), std::string::npos);
  EXPECT_EQ(trial.find("plotly.js v"), std::string::npos) << "the trial page does not embed it";
}

TEST(RunViewer, Base64AndPlotlyVersion) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");
  EXPECT_EQ(PlotlyVersion("/**\n* plotly.js v2.6.3\n*/", "x.js"), "2.6.3");
  EXPECT_THROW(PlotlyVersion("var x = 1;", "x.js"), std::runtime_error);
}

}  // namespace
}  // namespace nbv::experiments

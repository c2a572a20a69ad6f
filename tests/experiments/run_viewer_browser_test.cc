// Browser: the run viewer of a short real run (paper_box4, 4 s simulated) opened in
// headless Chromium (Debian's chromium) from a folder that holds nothing but view.html, with
// every host name unresolvable. The page reports its own errors into the DOM (#nbv-errors:
// window errors, rejected promises, console.error, loads the Content-Security-Policy
// blocked); the dumped DOM of ?frame=K must show frame K's image, probabilities and match
// counts as frames.csv has them, and a screenshot must not be blank.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "nbv/experiments/frame_keeper.h"
#include "nbv/experiments/run_viewer.h"
#include "run_command.h"

namespace nbv {
namespace {
namespace fs = std::filesystem;

const char* kChromium = "/usr/bin/chromium";

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int Col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

Csv ReadCsv(const fs::path& p) {
  std::ifstream in(p);
  Csv csv;
  std::string line;
  std::getline(in, line);
  csv.header = Split(line);
  while (std::getline(in, line)) csv.rows.push_back(Split(line));
  return csv;
}

struct Browser {
  int exit_code = -1;
  std::string dom;     // --dump-dom
  std::string log;     // stderr, with the page's console messages (--enable-logging)
};

// Headless Chromium on `url`, no network: every host name resolves to nothing.
Browser OpenInChromium(const std::string& url, const fs::path& work, const std::string& mode) {
  const fs::path profile = work / ("profile-" + mode);
  const fs::path out = work / (mode + ".out");
  const fs::path err = work / (mode + ".log");
  fs::remove_all(profile);
  std::string command = std::string("timeout 180 ") + kChromium +
                        " --headless --no-sandbox --disable-gpu --no-first-run"
                        " --disable-extensions --disable-background-networking"
                        " --disable-component-update --disable-sync"
                        " --host-resolver-rules='MAP * ~NOTFOUND'"
                        " --enable-logging=stderr --v=0 --virtual-time-budget=30000"
                        " --user-data-dir='" + profile.string() + "' ";
  if (mode == "screenshot") {
    command += "--window-size=1200,2300 --screenshot='" + (work / "screenshot.png").string() + "' ";
  } else {
    command += "--dump-dom ";
  }
  command += "'" + url + "' > '" + out.string() + "' 2> '" + err.string() + "'";
  Browser b;
  b.exit_code = test::RunCommand(command).exit_code;
  b.dom = ReadFile(out);
  b.log = ReadFile(err);
  return b;
}

// The page's console messages, as Chromium logs them.
std::vector<std::string> ConsoleLines(const std::string& log) {
  std::vector<std::string> lines;
  std::stringstream ss(log);
  for (std::string line; std::getline(ss, line);) {
    if (line.find(":CONSOLE") != std::string::npos) lines.push_back(line);
  }
  return lines;
}

std::string ErrorsElement(const std::string& dom) {
  const auto at = dom.find("id=\"nbv-errors\"");
  if (at == std::string::npos) return "<no #nbv-errors>";
  return dom.substr(at, dom.find("</div>", at) - at);
}

// data-value of the frame table cell for `model` and `field`.
std::string Cell(const std::string& dom, const std::string& model, const std::string& field) {
  const std::regex re("data-model=\"" + model + "\" data-field=\"" + field +
                      "\" data-value=\"([^\"]*)\"");
  std::smatch m;
  if (!std::regex_search(dom, m, re)) return "<missing>";
  return m[1];
}

class RunViewerBrowser : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    work_ = fs::path(NBV_BINARY_DIR) / "test_runs" / "viewer";
    fs::remove_all(work_);
    fs::create_directories(work_);
    run_ = work_ / "run";
    const std::string config = std::string(NBV_SOURCE_DIR) + "/experiments/configs/paper_box4.yaml";
    const std::string database = std::string(NBV_BINARY_DIR) + "/databases/box4.nbvdb";
    const auto r = test::RunCommand(std::string(NBV_EXE) + " run " + config + " --quiet --no-figures" +
                                    " --set duration_s=4 --set database=" + database + " --out " +
                                    run_.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto v = test::RunCommand(std::string(NBV_EXE) + " view " + run_.string());
    ASSERT_EQ(v.exit_code, 0) << v.output;
    // Alone in a folder: nothing but the page itself can be loaded.
    alone_ = work_ / "alone";
    fs::create_directories(alone_);
    fs::copy_file(run_ / "view.html", alone_ / "view.html");
  }
  static fs::path work_, run_, alone_;
};
fs::path RunViewerBrowser::work_, RunViewerBrowser::run_, RunViewerBrowser::alone_;

TEST_F(RunViewerBrowser, ChromiumIsInstalled) {
  ASSERT_EQ(access(kChromium, X_OK), 0) << kChromium << " missing: apt-get install chromium";
}

// The page's markup without what is inside its <script> elements.
std::string Markup(const std::string& page) {
  std::string out;
  size_t at = 0;
  while (true) {
    const size_t open = page.find("<script", at);
    if (open == std::string::npos) break;
    const size_t tag_end = page.find('>', open);
    const size_t close = page.find("</script>", tag_end);
    if (tag_end == std::string::npos || close == std::string::npos) break;
    out.append(page, at, tag_end + 1 - at);
    at = close;
  }
  out.append(page, at, std::string::npos);
  return out;
}

// The page's markup refers to nothing outside itself, and its policy forbids every load
// but inline scripts and styles and data: images (the browser tests below check that the
// scripts keep to it).
TEST_F(RunViewerBrowser, PageIsSelfContained) {
  const std::string page = ReadFile(run_ / "view.html");
  EXPECT_NE(page.find("plotly.js v"), std::string::npos) << "the library is embedded";
  const std::string markup = Markup(page);
  EXPECT_LT(markup.size(), 20000u) << "the library and the data are inside <script>";
  EXPECT_NE(markup.find("Content-Security-Policy"), std::string::npos);
  EXPECT_NE(markup.find("default-src 'none'"), std::string::npos);
  for (const char* ref : {"src=", "href=", "<link", "url(", "@import", "http:", "https:"}) {
    EXPECT_EQ(markup.find(ref), std::string::npos) << ref << " in the markup";
  }
}

// The kept frames agree with frames.csv: an image per frame, and per model as many
// matched features in features.csv as frames.csv's matches_<model>.
TEST_F(RunViewerBrowser, KeptFramesAgreeWithFramesCsv) {
  const Csv frames = ReadCsv(run_ / "frames.csv");
  const Csv features = ReadCsv(run_ / "features.csv");
  ASSERT_GE(frames.rows.size(), 10u);
  const std::vector<std::string> models = {"box1", "box2", "box3", "box4"};
  int total_matches = 0;
  for (const auto& row : frames.rows) {
    const int frame = std::stoi(row[frames.Col("frame")]);
    EXPECT_TRUE(fs::exists(run_ / experiments::FrameKeeper::ImageName(frame))) << frame;
    int num_features = 0;
    std::vector<int> matched(models.size(), 0);
    for (const auto& f : features.rows) {
      if (std::stoi(f[features.Col("frame")]) != frame) continue;
      ++num_features;
      for (size_t m = 0; m < models.size(); ++m) {
        matched[m] += std::stoi(f[features.Col(models[m] + "_feature")]) >= 0 ? 1 : 0;
      }
    }
    EXPECT_EQ(num_features, std::stoi(row[frames.Col("features")])) << "frame " << frame;
    for (size_t m = 0; m < models.size(); ++m) {
      EXPECT_EQ(matched[m], std::stoi(row[frames.Col("matches_" + models[m])]))
          << "frame " << frame << " " << models[m];
      total_matches += matched[m];
    }
  }
  EXPECT_GT(total_matches, 0);
}

// ?frame=K: the page shows frame K's image, probabilities and match counts as frames.csv
// has them, with no error, no console message and nothing loaded.
TEST_F(RunViewerBrowser, FrameKShowsFramesCsvRowK) {
  const Csv frames = ReadCsv(run_ / "frames.csv");
  const std::vector<std::string> models = {"box1", "box2", "box3", "box4"};
  // K: the frame with the most matches to the true model, not the last (the default view).
  size_t k = 0;
  for (size_t r = 0; r + 1 < frames.rows.size(); ++r) {
    if (std::stoi(frames.rows[r][frames.Col("matches_box2")]) >
        std::stoi(frames.rows[k][frames.Col("matches_box2")])) {
      k = r;
    }
  }
  const int K = std::stoi(frames.rows[k][frames.Col("frame")]);
  ASSERT_GT(std::stoi(frames.rows[k][frames.Col("matches_box2")]), 0);
  const Browser b = OpenInChromium("file://" + (alone_ / "view.html").string() + "?frame=" +
                                       std::to_string(K),
                                   work_, "frame");
  ASSERT_EQ(b.exit_code, 0) << b.log;
  ASSERT_NE(b.dom.find("data-state=\"ready\""), std::string::npos)
      << ErrorsElement(b.dom) << "\n" << b.log.substr(0, 4000);
  EXPECT_NE(b.dom.find("id=\"nbv-errors\" data-count=\"0\""), std::string::npos)
      << ErrorsElement(b.dom);
  EXPECT_TRUE(ConsoleLines(b.log).empty()) << ConsoleLines(b.log).front();
  EXPECT_NE(b.dom.find("data-frame=\"" + std::to_string(K) + "\""), std::string::npos);

  for (const std::string& m : models) {
    const std::string p = Cell(b.dom, m, "p");
    const std::string matches = Cell(b.dom, m, "matches");
    ASSERT_NE(p, "<missing>") << m;
    EXPECT_DOUBLE_EQ(std::stod(p), std::stod(frames.rows[k][frames.Col("p_" + m)])) << m;
    EXPECT_EQ(matches, frames.rows[k][frames.Col("matches_" + m)]) << m;
    EXPECT_NE(Cell(b.dom, m, "log_likelihood"), "") << m;
  }
  // The camera plot draws frame K's JPEG and no other image.
  const auto camera = b.dom.find("id=\"camera\"");
  const auto ring = b.dom.find("id=\"ring\"");
  ASSERT_NE(camera, std::string::npos);
  ASSERT_NE(ring, std::string::npos);
  const std::string plot = b.dom.substr(camera, ring - camera);
  EXPECT_NE(plot.find("data-image-frame=\"" + std::to_string(K) + "\""), std::string::npos);
  const std::string jpeg =
      "data:image/jpeg;base64," +
      experiments::Base64(ReadFile(run_ / experiments::FrameKeeper::ImageName(K)));
  EXPECT_NE(plot.find(jpeg), std::string::npos) << "frame " << K << "'s image is not shown";
  const auto first = plot.find("data:image/jpeg;base64,");
  EXPECT_EQ(plot.find("data:image/jpeg;base64,", first + 1), std::string::npos)
      << "more than one image in the camera plot";
  // Every top-level key of summary.json (one a line, indented by two) is on the page.
  const std::string summary = ReadFile(run_ / "summary.json");
  const std::regex key("\n  \"([a-z_0-9]+)\":");
  for (auto it = std::sregex_iterator(summary.begin(), summary.end(), key);
       it != std::sregex_iterator(); ++it) {
    EXPECT_NE(b.dom.find("data-key=\"" + (*it)[1].str() + "\""), std::string::npos) << (*it)[1];
  }
}

// The detector works: the same page with one image from the network reports it.
TEST_F(RunViewerBrowser, ANetworkLoadIsReported) {
  std::string page = ReadFile(alone_ / "view.html");
  const auto body = page.rfind("</body>");
  ASSERT_NE(body, std::string::npos);
  page.insert(body, "<img src=\"https://example.org/needs-the-network.png\">");
  const fs::path dir = work_ / "network";
  fs::create_directories(dir);
  std::ofstream(dir / "view.html", std::ios::binary) << page;
  const Browser b = OpenInChromium("file://" + (dir / "view.html").string(), work_, "network");
  ASSERT_EQ(b.exit_code, 0) << b.log;
  EXPECT_EQ(b.dom.find("id=\"nbv-errors\" data-count=\"0\""), std::string::npos);
  EXPECT_NE(ErrorsElement(b.dom).find("needs-the-network.png"), std::string::npos)
      << ErrorsElement(b.dom);
}

// A screenshot of the page is not blank: plots, image and tables drew something.
TEST_F(RunViewerBrowser, ScreenshotIsNotBlank) {
  const Browser b = OpenInChromium("file://" + (alone_ / "view.html").string(), work_, "screenshot");
  ASSERT_EQ(b.exit_code, 0) << b.log;
  const cv::Mat shot = cv::imread((work_ / "screenshot.png").string());
  ASSERT_FALSE(shot.empty()) << b.log;
  EXPECT_EQ(shot.cols, 1200);
  cv::Mat gray;
  cv::Scalar mean, stddev;
  cv::meanStdDev(shot, mean, stddev);
  EXPECT_GT(stddev[0], 15.0);
  // Not white: at least 5% of the pixels carry ink (lines, text, the camera image).
  cv::Mat ink;
  cv::inRange(shot, cv::Scalar(0, 0, 0), cv::Scalar(230, 230, 230), ink);
  EXPECT_GT(cv::countNonZero(ink), shot.total() / 20);
}

// A sweep of one trial (the run above): the index page and the trial's page, which loads
// the library from the sweep folder, open with no error and the index links the trial.
TEST_F(RunViewerBrowser, SweepIndexAndTrialPageLoad) {
  const fs::path sweep = work_ / "sweep";
  const std::string id = "box2__information_gain__s1";
  fs::create_directories(sweep / "trials");
  fs::copy(run_, sweep / "trials" / id, fs::copy_options::recursive);
  fs::remove(sweep / "trials" / id / "view.html");
  std::ofstream(sweep / "summary.csv") << "trial,planner,true_model,decisions_to_identify\n"
                                       << id << ",information_gain,box2,\n";
  const auto v = test::RunCommand(std::string(NBV_EXE) + " view " + sweep.string());
  ASSERT_EQ(v.exit_code, 0) << v.output;
  for (const fs::path& page : {sweep / "view.html", sweep / "trials" / id / "view.html"}) {
    const Browser b = OpenInChromium("file://" + page.string(), work_, "sweep");
    ASSERT_EQ(b.exit_code, 0) << b.log;
    EXPECT_NE(b.dom.find("data-state=\"ready\""), std::string::npos) << page << "\n"
                                                                     << ErrorsElement(b.dom);
    EXPECT_NE(b.dom.find("id=\"nbv-errors\" data-count=\"0\""), std::string::npos)
        << page << "\n" << ErrorsElement(b.dom);
    EXPECT_TRUE(ConsoleLines(b.log).empty()) << page << "\n" << ConsoleLines(b.log).front();
    if (page.filename() == "view.html" && page.parent_path() == sweep) {
      EXPECT_NE(b.dom.find("href=\"trials/" + id + "/view.html\""), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace nbv

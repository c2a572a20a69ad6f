#include "nbv/experiments/run_viewer.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <algorithm>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "csv_table.h"
#include "nbv/experiments/frame_keeper.h"

namespace nbv::experiments {
namespace fs = std::filesystem;
// Keys keep their order: summary.json shows as the run wrote it.
using json = nlohmann::ordered_json;

namespace {

std::string ReadText(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(what + ": cannot read '" + path.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteTextAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("nbv view: cannot write '" + tmp.string() + "'");
  }
  fs::rename(tmp, path);
}

// A cell as JSON: a number when it is one (non-finite: null), null when empty, else text.
json Cell(const std::string& cell) {
  if (cell.empty() || cell == "nan" || cell == "-nan" || cell == "inf" || cell == "-inf") {
    return nullptr;
  }
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() && *end == '\0') return std::isfinite(v) ? json(v) : json(nullptr);
  return cell;
}

// A table as {column: [values...]}, the columns the page needs checked to be numbers.
json Columns(const CsvTable& t, const std::vector<std::string>& numeric) {
  for (const std::string& name : numeric) {
    const int c = t.RequireColumn(name);
    for (size_t r = 0; r < t.rows.size(); ++r) t.Number(r, c);  // throws naming the cell
  }
  json out = json::object();
  for (size_t c = 0; c < t.header.size(); ++c) {
    json values = json::array();
    for (const auto& row : t.rows) values.push_back(Cell(row[c]));
    out[t.header[c]] = std::move(values);
  }
  return out;
}

std::vector<std::string> ModelNames(const CsvTable& frames) {
  std::vector<std::string> names;
  for (const std::string& h : frames.header) {
    if (h.rfind("p_", 0) == 0) names.push_back(h.substr(2));
  }
  if (names.empty()) {
    throw std::runtime_error("'" + frames.path + "': no p_<model> column (not a run's frames.csv)");
  }
  return names;
}

json ReadSummary(const fs::path& path) {
  if (!fs::exists(path)) return nullptr;  // a run still going, or killed
  const std::string text = ReadText(path, "nbv view");
  try {
    json summary = json::parse(text);
    if (!summary.is_object()) {
      throw std::runtime_error("'" + path.string() + "': not a JSON object");
    }
    return summary;
  } catch (const json::parse_error& e) {
    throw std::runtime_error("'" + path.string() + "': not valid JSON (" + e.what() + ")");
  }
}

// The ring radius of the resolved config (ring.radius_m), 0 when it does not say.
double RingRadius(const std::string& config_yaml, const fs::path& path) {
  if (config_yaml.empty()) return 0.0;
  try {
    const YAML::Node root = YAML::Load(config_yaml);
    if (root["ring"] && root["ring"]["radius_m"]) return root["ring"]["radius_m"].as<double>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("'" + path.string() + "': " + e.what());
  }
  return 0.0;
}

// JSON inside <script type="application/json">: "</script" or "<!--" in a string would
// change how the HTML parser reads the element. '<' only occurs inside JSON strings, where
// \u003c is the same character.
std::string ScriptSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// The template with each {{KEY}} replaced by values[KEY], in one pass over the template
// (so a value is never searched for placeholders). Throws naming the template for an
// unknown key or a key that does not occur.
std::string Substitute(const std::string& text, const std::map<std::string, std::string>& values,
                       const std::string& template_path) {
  std::string out;
  std::map<std::string, int> seen;
  size_t at = 0;
  while (true) {
    const size_t open = text.find("{{", at);
    if (open == std::string::npos) break;
    const size_t close = text.find("}}", open);
    if (close == std::string::npos) break;
    const std::string key = text.substr(open + 2, close - open - 2);
    const auto it = values.find(key);
    if (it == values.end()) {
      throw std::runtime_error("'" + template_path + "': unknown placeholder {{" + key + "}}");
    }
    out.append(text, at, open - at);
    out += it->second;
    ++seen[key];
    at = close + 2;
  }
  out.append(text, at, std::string::npos);
  for (const auto& [key, value] : values) {
    if (seen[key] == 0) {
      throw std::runtime_error("'" + template_path + "': has no {{" + key + "}}");
    }
  }
  return out;
}

struct Library {
  std::string text;     // the library's source
  std::string version;  // from its banner
};

Library LoadLibrary(const ViewOptions& options) {
  if (!fs::exists(options.plotly_js)) {
    throw std::runtime_error("nbv view: the charting library '" + options.plotly_js +
                             "' is missing (Debian package python3-plotly; make deps)");
  }
  Library lib;
  lib.text = ReadText(options.plotly_js, "nbv view");
  lib.version = PlotlyVersion(lib.text, options.plotly_js);
  if (lib.text.find("</script") != std::string::npos) {
    throw std::runtime_error("nbv view: '" + options.plotly_js + "' contains </script>");
  }
  return lib;
}

// The page: template + the library (inline, or loaded from `library_src`) + script + data.
std::string Page(const ViewOptions& options, const std::string& kind, const Library& lib,
                 const std::string& library_src, const json& data, const std::string& title) {
  const fs::path dir = options.viewer_dir;
  const std::string template_path = (dir / (kind + ".html")).string();
  const std::string page = ReadText(dir / "page_head.html", "nbv view") +
                           ReadText(template_path, "nbv view") +
                           ReadText(dir / "page_tail.html", "nbv view");
  const std::string script = ReadText(dir / (kind + ".js"), "nbv view");
  const std::string common = ReadText(dir / "common.js", "nbv view");
  const std::string style = ReadText(dir / "view.css", "nbv view");
  const std::string library =
      library_src.empty() ? "<script>\n" + lib.text + "\n</script>"
                          : "<script src=\"" + library_src + "\"></script>";
  return Substitute(page, {{"TITLE", HtmlEscape(title)}, {"STYLE", style}, {"LIBRARY", library},
                           {"SCRIPT", common + "\n" + script},
                           {"DATA", ScriptSafe(data.dump())}},
                    template_path);
}

json RunData(const fs::path& run, const std::string& plotly_version) {
  const CsvTable frames = ReadCsvTable((run / "frames.csv").string());
  const std::vector<std::string> models = ModelNames(frames);
  std::vector<std::string> numeric = {"frame", "t", "entropy_bits"};
  for (const std::string& m : models) {
    numeric.push_back("p_" + m);
    numeric.push_back("matches_" + m);
  }
  json data;
  data["run_dir"] = fs::absolute(run).lexically_normal().string();
  data["plotly_version"] = plotly_version;
  data["models"] = models;
  data["frames"] = Columns(frames, numeric);
  const fs::path decisions = run / "decisions.csv";
  data["decisions"] = fs::exists(decisions)
                          ? Columns(ReadCsvTable(decisions.string()),
                                    {"decision", "frame", "t", "candidate", "camera_x", "camera_y",
                                     "chosen"})
                          : json(nullptr);
  data["summary"] = ReadSummary(run / "summary.json");
  const fs::path version = run / "version.txt";
  data["version"] = fs::exists(version) ? ReadText(version, "nbv view") : "";
  const fs::path config = run / "config.yaml";
  const std::string config_yaml = fs::exists(config) ? ReadText(config, "nbv view") : "";
  data["config_yaml"] = config_yaml;
  data["ring_radius_m"] = RingRadius(config_yaml, config);

  // What --keep-frames kept: images, features and per-frame details.
  const fs::path features = run / "features.csv";
  const fs::path details = run / "frame_details.csv";
  std::vector<std::string> feature_numeric = {"frame", "feature", "u", "v", "disparity_px"};
  for (const std::string& m : models) {
    feature_numeric.push_back(m + "_feature");
    feature_numeric.push_back(m + "_inlier");
  }
  data["features"] = fs::exists(features)
                         ? Columns(ReadCsvTable(features.string()), feature_numeric)
                         : json(nullptr);
  data["details"] = fs::exists(details)
                        ? Columns(ReadCsvTable(details.string()), {"frame", "camera_x", "camera_y",
                                                                   "camera_heading"})
                        : json(nullptr);
  json images = json::array();
  int width = 0, height = 0;
  const int frame_column = frames.RequireColumn("frame");
  for (size_t r = 0; r < frames.rows.size(); ++r) {
    const int frame = static_cast<int>(frames.Number(r, frame_column));
    const fs::path image = run / FrameKeeper::ImageName(frame);
    if (!fs::exists(image)) {
      images.push_back(nullptr);
      continue;
    }
    if (width == 0) {
      const cv::Mat first = cv::imread(image.string());
      if (first.empty()) throw std::runtime_error("'" + image.string() + "': not an image");
      width = first.cols;
      height = first.rows;
    }
    images.push_back("data:image/jpeg;base64," + Base64(ReadText(image, "nbv view")));
  }
  data["images"] = std::move(images);
  data["image_size"] = {width, height};
  return data;
}

}  // namespace

std::string ViewOptions::DefaultPlotlyJs() { return NBV_PLOTLY_JS; }
std::string ViewOptions::DefaultViewerDir() {
  return std::string(NBV_SOURCE_DIR) + "/experiments/viewer";
}

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string PlotlyVersion(const std::string& js_text, const std::string& path) {
  static const std::regex kBanner(R"(plotly\.js v([0-9]+\.[0-9]+\.[0-9]+))");
  std::smatch m;
  const std::string head = js_text.substr(0, 2000);
  if (!std::regex_search(head, m, kBanner)) {
    throw std::runtime_error("'" + path + "': no 'plotly.js vX.Y.Z' banner (not plotly.js?)");
  }
  return m[1];
}

std::string WriteRunView(const std::string& run_dir, const ViewOptions& options) {
  const Library lib = LoadLibrary(options);
  const fs::path run(run_dir);
  if (!fs::exists(run / "frames.csv")) {
    throw std::runtime_error("nbv view: '" + run_dir + "' has no frames.csv (not a run directory)");
  }
  const json data = RunData(run, lib.version);
  const fs::path out = run / "view.html";
  const std::string title = "nbv run " + fs::absolute(run).lexically_normal().filename().string();
  WriteTextAtomically(out, Page(options, "run_view", lib, "", data, title));
  return out.string();
}

std::string WriteSweepView(const std::string& sweep_dir, const ViewOptions& options) {
  const Library lib = LoadLibrary(options);
  const fs::path sweep(sweep_dir);
  const fs::path trials = sweep / "trials";
  if (!fs::is_directory(trials)) {
    throw std::runtime_error("nbv view: '" + sweep_dir + "' has no trials/ (not a sweep directory)");
  }
  // One copy of the library for every trial page.
  const std::string library_name = "plotly-" + lib.version + ".js";
  WriteTextAtomically(sweep / library_name, lib.text);
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(trials)) {
    if (e.is_directory() && fs::exists(e.path() / "frames.csv")) dirs.push_back(e.path());
  }
  std::sort(dirs.begin(), dirs.end());
  json pages = json::array();
  for (const fs::path& d : dirs) {
    const json data = RunData(d, lib.version);
    WriteTextAtomically(d / "view.html",
                        Page(options, "run_view", lib, "../../" + library_name, data,
                             "nbv trial " + d.filename().string()));
    pages.push_back({{"trial", d.filename().string()},
                     {"page", "trials/" + d.filename().string() + "/view.html"},
                     {"finished", fs::exists(d / "summary.json")}});
  }
  json data;
  data["sweep_dir"] = fs::absolute(sweep).lexically_normal().string();
  data["plotly_version"] = lib.version;
  data["trials"] = std::move(pages);
  const fs::path summary = sweep / "summary.csv";
  data["summary"] = fs::exists(summary) ? Columns(ReadCsvTable(summary.string()), {})
                                        : json(nullptr);
  json figures = json::array();
  std::vector<fs::path> pngs;
  for (const auto& e : fs::directory_iterator(sweep)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("fig4_", 0) == 0 && e.path().extension() == ".png") pngs.push_back(e.path());
  }
  std::sort(pngs.begin(), pngs.end());
  for (const fs::path& p : pngs) {
    figures.push_back({{"name", p.filename().string()},
                       {"src", "data:image/png;base64," + Base64(ReadText(p, "nbv view"))}});
  }
  data["fig4"] = std::move(figures);
  const fs::path out = sweep / "view.html";
  const std::string title =
      "nbv sweep " + fs::absolute(sweep).lexically_normal().filename().string();
  WriteTextAtomically(out, Page(options, "sweep_view", lib, library_name, data, title));
  return out.string();
}

std::string WriteView(const std::string& dir, const ViewOptions& options) {
  if (fs::exists(fs::path(dir) / "frames.csv")) return WriteRunView(dir, options);
  if (fs::is_directory(fs::path(dir) / "trials")) return WriteSweepView(dir, options);
  throw std::runtime_error("nbv view: '" + dir +
                           "' is neither a run directory (frames.csv) nor a sweep directory "
                           "(trials/)");
}

}  // namespace nbv::experiments

#pragma once
// Checks a run directory (experiments/run_directory.h) as a reader downstream sees it:
// after a run that ended any way, each CSV has a header and whole rows of exactly its
// columns (nothing cut mid-line), frames.csv's numbers parse and its frames and times
// increase, and summary.json parses and agrees with the CSVs (its frame and decision counts
// are the rows written). For tests and benchmarks of runs that end early (faults, signals).

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace nbv::test {

/// One CSV file read strictly.
struct CsvFile {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// Splits on commas (the run directory writes no quoted fields).
inline std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

/// Reads `path`; appends to `problems` (naming the file and line) a missing file, an empty
/// one, a last line without its newline (a row cut short) and a row whose field count is
/// not the header's.
inline CsvFile ReadCsvStrict(const std::filesystem::path& path, std::vector<std::string>* problems) {
  CsvFile csv;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    problems->push_back(path.string() + ": missing");
    return csv;
  }
  std::ostringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  if (s.empty()) {
    problems->push_back(path.string() + ": empty (no header)");
    return csv;
  }
  if (s.back() != '\n') problems->push_back(path.string() + ": last line has no newline (cut short)");
  std::istringstream lines(s);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    std::vector<std::string> fields = SplitCsvLine(line);
    if (number == 1) {
      csv.header = std::move(fields);
      continue;
    }
    if (fields.size() != csv.header.size()) {
      problems->push_back(path.string() + ":" + std::to_string(number) + ": " +
                          std::to_string(fields.size()) + " fields, the header has " +
                          std::to_string(csv.header.size()));
      continue;
    }
    csv.rows.push_back(std::move(fields));
  }
  return csv;
}

/// True for "" (no value, e.g. no ground truth on hardware) or a whole number strtod reads
/// (nan and inf included).
inline bool IsCsvNumber(const std::string& field) {
  if (field.empty()) return true;
  char* end = nullptr;
  std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size();
}

/// What CheckRunDirectory found.
struct RunDirectoryCheck {
  std::vector<std::string> problems;  ///< empty: the directory is valid and complete
  int frames = 0;                     ///< rows of frames.csv
  int decisions = 0;                  ///< distinct decisions in decisions.csv
  double last_frame_t = -1.0;         ///< frames.csv's last t (s), -1 without frames
  double max_frame_gap_s = 0.0;       ///< longest t step between consecutive frames (s)
  nlohmann::json summary;             ///< summary.json (null when missing or invalid)
};

/// Checks `dir` as a finished run that ended by `ended_by` (summary.json's key).
inline RunDirectoryCheck CheckRunDirectory(const std::filesystem::path& dir,
                                           const std::string& ended_by) {
  RunDirectoryCheck c;
  std::vector<std::string>& p = c.problems;
  for (const char* name : {"config.yaml", "version.txt"}) {
    if (!std::filesystem::exists(dir / name)) p.push_back((dir / name).string() + ": missing");
  }
  const CsvFile frames = ReadCsvStrict(dir / "frames.csv", &p);
  c.frames = static_cast<int>(frames.rows.size());
  double previous_t = -1e300;
  long previous_frame = -1;
  for (std::size_t r = 0; r < frames.rows.size(); ++r) {
    const std::vector<std::string>& row = frames.rows[r];
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (!IsCsvNumber(row[k])) {
        p.push_back("frames.csv row " + std::to_string(r + 1) + ": " + frames.header[k] + " = '" +
                    row[k] + "' is not a number");
      }
    }
    const long frame = std::strtol(row.at(0).c_str(), nullptr, 10);
    const double t = std::strtod(row.at(1).c_str(), nullptr);
    if (frame <= previous_frame || t < previous_t) {
      p.push_back("frames.csv row " + std::to_string(r + 1) + ": frame " + row[0] + " at t " +
                  row[1] + " does not follow the row before");
    }
    if (r > 0) c.max_frame_gap_s = std::max(c.max_frame_gap_s, t - previous_t);
    previous_frame = frame;
    previous_t = t;
    c.last_frame_t = t;
  }
  const CsvFile decisions = ReadCsvStrict(dir / "decisions.csv", &p);
  std::set<std::string> decision_ids;
  for (const auto& row : decisions.rows) decision_ids.insert(row.at(0));
  c.decisions = static_cast<int>(decision_ids.size());
  for (const char* name : {"features.csv", "frame_details.csv"}) {
    if (std::filesystem::exists(dir / name)) ReadCsvStrict(dir / name, &p);
  }
  std::ifstream summary(dir / "summary.json");
  if (!summary) {
    p.push_back((dir / "summary.json").string() + ": missing");
    return c;
  }
  try {
    c.summary = nlohmann::json::parse(summary);
  } catch (const nlohmann::json::exception& e) {
    p.push_back("summary.json: " + std::string(e.what()));
    return c;
  }
  if (c.summary.value("ended_by", std::string()) != ended_by) {
    p.push_back("summary.json: ended_by " + c.summary["ended_by"].dump() + ", expected \"" +
                ended_by + "\"");
  }
  if (c.summary.value("frames", -1) != c.frames) {
    p.push_back("summary.json: frames " + c.summary["frames"].dump() + " but frames.csv has " +
                std::to_string(c.frames) + " rows");
  }
  if (c.summary.value("decisions", -1) != c.decisions) {
    p.push_back("summary.json: decisions " + c.summary["decisions"].dump() +
                " but decisions.csv has " + std::to_string(c.decisions));
  }
  return c;
}

}  // namespace nbv::test

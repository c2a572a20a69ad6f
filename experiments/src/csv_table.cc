#include "csv_table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace nbv::experiments {
namespace {

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  size_t begin = 0;
  while (true) {
    const size_t comma = line.find(',', begin);
    cells.push_back(line.substr(begin, comma - begin));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return cells;
}

}  // namespace

int CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::RequireColumn(const std::string& name) const {
  const int c = Column(name);
  if (c < 0) throw std::runtime_error("'" + path + "': no column '" + name + "'");
  return c;
}

double CsvTable::Number(size_t row, int column) const {
  const std::string& cell = rows.at(row).at(column);
  if (cell.empty() || cell == "nan" || cell == "-nan") return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (end == cell.c_str() || *end != '\0') {
    throw std::runtime_error("'" + path + "' line " + std::to_string(row + 2) + ", column '" +
                             header.at(column) + "': '" + cell + "' is not a number");
  }
  return std::isfinite(v) ? v : std::nan("");
}

CsvTable ReadCsvTable(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  CsvTable t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line) || line.empty()) {
    throw std::runtime_error("'" + path + "': empty (no header line)");
  }
  t.header = SplitCells(line);
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells = SplitCells(line);
    if (cells.size() != t.header.size()) {
      throw std::runtime_error("'" + path + "' line " + std::to_string(n) + ": " +
                               std::to_string(cells.size()) + " cells, the header has " +
                               std::to_string(t.header.size()));
    }
    t.rows.push_back(std::move(cells));
  }
  return t;
}

}  // namespace nbv::experiments

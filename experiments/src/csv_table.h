#pragma once

#include <string>
#include <vector>

namespace nbv::experiments {

/// A comma-separated file as the run directory writes it: a header line, then rows of
/// plain cells (no quoting: the testbed never writes a comma inside a cell).
struct CsvTable {
  std::string path;                              ///< for error messages
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;    ///< every row has header.size() cells

  /// Index of column `name`, or -1.
  int Column(const std::string& name) const;
  /// Index of column `name`; throws std::runtime_error naming the file and column.
  int RequireColumn(const std::string& name) const;
  /// The cell as a number: "nan", "inf" and empty cells are NaN. Throws
  /// std::runtime_error naming the file, line, column and value when it is not a number.
  double Number(size_t row, int column) const;
};

/// Reads `path`. Throws std::runtime_error naming the file when it cannot be read, is
/// empty, or a row's number of cells differs from the header's (with the line number).
CsvTable ReadCsvTable(const std::string& path);

}  // namespace nbv::experiments

// Reading comma-separated text: the records of a file (blank lines and '#' comments skipped, cells
// trimmed) and whole-cell numbers. The profile and path readers build on it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace tsa {

/// One non-empty, non-comment line.
struct CsvRecord {
  std::size_t line_number = 0;     ///< 1-based, in the text
  std::string text;                ///< the line, trimmed
  std::vector<std::string> cells;  ///< split at commas, each trimmed; a trailing comma gives an empty last cell
};

/// Every record of `text`, in order.
std::vector<CsvRecord> SplitCsvRecords(const std::string& text);

/// Parses a whole cell as a double (strtod: "nan" and "inf" in any case are numbers); false on an empty
/// cell, trailing characters or a value out of range.
bool ParseCsvNumber(const std::string& cell, double* value);

/// "line N: ", the prefix of a record's error.
std::string CsvWhere(const CsvRecord& record);

}  // namespace tsa

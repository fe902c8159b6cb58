#include "terrain_speed_arbiter/core/common/csv.h"

#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace tsa {
namespace {

std::string Trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

}  // namespace

std::vector<CsvRecord> SplitCsvRecords(const std::string& text) {
  std::vector<CsvRecord> records;
  std::istringstream in(text);
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    CsvRecord record;
    record.text = Trim(line);
    if (record.text.empty() || record.text[0] == '#') continue;
    record.line_number = line_number;
    std::istringstream row(record.text);
    std::string cell;
    while (std::getline(row, cell, ',')) record.cells.push_back(Trim(cell));
    if (record.text.back() == ',') record.cells.emplace_back();
    records.push_back(std::move(record));
  }
  return records;
}

bool ParseCsvNumber(const std::string& cell, double* value) {
  if (cell.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size() || errno == ERANGE) return false;
  *value = parsed;
  return true;
}

std::string CsvWhere(const CsvRecord& record) { return "line " + std::to_string(record.line_number) + ": "; }

}  // namespace tsa

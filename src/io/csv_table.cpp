#include "liraco/io/csv_table.hpp"

#include <algorithm>
#include <optional>
#include <sstream>

#include "liraco/io/file_bytes.hpp"
#include "liraco/util/input_error.hpp"
#include "liraco/util/checked_number.hpp"

namespace liraco {
namespace {

std::vector<std::string> split_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) {
    cell.erase(std::remove_if(cell.begin(), cell.end(), [](char c) { return c == '\r' || c == ' '; }),
               cell.end());
    cells.push_back(cell);
  }
  return cells;
}

double parse_cell(const std::string& cell, const std::string& name, std::size_t line_number) {
  const std::optional<double> value = parse_finite_number(cell);
  if (!value)
    throw InputError(name, "line " + std::to_string(line_number) + ": '" + cell + "' is not a finite number");
  return *value;
}

}  // namespace

std::size_t CsvTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw InputError(source_path, "has no column '" + name + "'");
  return static_cast<std::size_t>(it - columns.begin());
}

CsvTable parse_csv_table(const std::string& text, const std::string& name) {
  CsvTable table;
  table.source_path = name;
  std::istringstream in(text);
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    std::vector<std::string> cells = split_line(line);
    if (table.columns.empty()) {
      table.columns = std::move(cells);
      continue;
    }
    if (cells.size() != table.columns.size())
      throw InputError(name, "line " + std::to_string(line_number) + " has " +
                                 std::to_string(cells.size()) + " cells, the header " +
                                 std::to_string(table.columns.size()));
    std::vector<double> row;
    for (const std::string& cell : cells) row.push_back(parse_cell(cell, name, line_number));
    table.rows.push_back(std::move(row));
    table.line_numbers.push_back(line_number);
  }
  if (table.columns.empty()) throw InputError(name, "empty CSV file (no header)");
  return table;
}

CsvTable load_csv_table(const std::string& path) { return parse_csv_table(read_file_text(path), path); }

}  // namespace liraco

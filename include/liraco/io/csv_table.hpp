#pragma once
// A small numeric CSV table with a header row (the datasets' pose and odometry files).
#include <string>
#include <vector>

namespace liraco {

struct CsvTable {
  std::string source_path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> line_numbers;  // of each row in the file, from 1
  // Index of a named column; throws InputError naming the file when absent.
  std::size_t column(const std::string& name) const;
};

// Throws InputError on a missing header, a ragged row or a cell that is not a finite number.
CsvTable parse_csv_table(const std::string& text, const std::string& name);
CsvTable load_csv_table(const std::string& path);

}  // namespace liraco

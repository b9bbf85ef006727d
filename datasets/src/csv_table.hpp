#pragma once
// CSV tables of imported records: a header row naming the columns, then one row of numbers per line.
// Comma separated with optional whitespace around cells; blank lines and lines whose first non-blank
// character is '#' are skipped; CRLF accepted. Every cell is a finite number (C locale, optional sign,
// exponent allowed). Errors throw ImportError naming the file and the line.

#include <string>
#include <string_view>
#include <vector>

namespace wingrock::datasets::detail {

struct CsvTable {
  std::vector<std::string> names;             // header, in file order
  std::vector<std::vector<double>> columns;   // columns[j][i]: column j, data row i
  int header_line = 0;                        // 1-based line numbers
  std::vector<int> row_lines;                 // line of each data row
  std::size_t rows() const { return row_lines.size(); }
};

// `file_label` is the file name used in error messages. An empty table (header only) is returned as
// such; the caller decides whether that is an error.
CsvTable parse_csv(std::string_view text, const std::string& file_label);

}  // namespace wingrock::datasets::detail

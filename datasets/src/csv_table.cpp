#include "csv_table.hpp"

#include <charconv>
#include <cmath>
#include <set>

#include "wingrock/datasets/manifest_import.hpp"

namespace wingrock::datasets::detail {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  while (true) {
    const auto comma = line.find(',');
    cells.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return cells;
}

bool valid_column_name(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
          c == '.'))
      return false;
  return true;
}

}  // namespace

CsvTable parse_csv(std::string_view text, const std::string& file_label) {
  CsvTable table;
  bool have_header = false;
  int line_number = 0;
  while (!text.empty()) {
    const auto newline = text.find('\n');
    const std::string_view raw = text.substr(0, newline);
    text.remove_prefix(newline == std::string_view::npos ? text.size() : newline + 1);
    ++line_number;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto cells = split_cells(line);

    if (!have_header) {
      std::set<std::string_view> seen;
      for (const auto cell : cells) {
        if (!valid_column_name(cell))
          throw ImportError(file_label, line_number,
                            "header: column name '" + std::string(cell) +
                                "' must be non-empty and use only letters, digits, '_', '-', '.'" +
                                (cell.empty() ? "" : " (is the first line a header row?)"));
        if (!seen.insert(cell).second)
          throw ImportError(file_label, line_number, "header: column '" + std::string(cell) + "' appears twice");
        table.names.emplace_back(cell);
      }
      table.columns.resize(table.names.size());
      table.header_line = line_number;
      have_header = true;
      continue;
    }

    if (cells.size() != table.names.size())
      throw ImportError(file_label, line_number,
                        "expected " + std::to_string(table.names.size()) + " cells (one per header column), got " +
                            std::to_string(cells.size()));
    for (std::size_t j = 0; j < cells.size(); ++j) {
      std::string_view cell = cells[j];
      const std::string shown(cell);
      if (cell.size() > 1 && cell.front() == '+' && cell[1] != '-' && cell[1] != '+') cell.remove_prefix(1);
      double value = 0.0;
      const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (error == std::errc::result_out_of_range && end == cell.data() + cell.size())
        throw ImportError(file_label, line_number,
                          "column '" + table.names[j] + "': cell '" + shown + "' is out of the range of a double");
      if (cell.empty() || error != std::errc() || end != cell.data() + cell.size())
        throw ImportError(file_label, line_number,
                          "column '" + table.names[j] + "': " +
                              (shown.empty() ? std::string("empty cell") : "non-numeric cell '" + shown + "'"));
      if (!std::isfinite(value))
        throw ImportError(file_label, line_number,
                          "column '" + table.names[j] + "': cell '" + shown + "' is not finite (NaN or Inf)");
      table.columns[j].push_back(value);
    }
    table.row_lines.push_back(line_number);
  }
  if (!have_header) throw ImportError(file_label, 0, "no header row (the file is empty or only comments)");
  return table;
}

}  // namespace wingrock::datasets::detail

#include "shared/tables/csv_table.h"

#include <charconv>
#include <cstdio>
#include <cmath>
#include <string>

namespace sortie::tables {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

Error At(std::string_view file, int line, const std::string& what) {
  return Error{std::string(file) + ":" + std::to_string(line) + ": " + what};
}

// Breakpoints in the files are printed decimals (e.g. 0.2 * 3 = 0.6); accept them when
// they agree with the expected k * step to far better than the printed precision.
bool SameBreakpoint(double found, double expected) {
  return std::fabs(found - expected) <= 1e-9 * std::fmax(1.0, std::fabs(expected));
}

std::string DescribeAxis(const UniformAxis& axis) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%d breakpoints %g..%g step %g", axis.Count(),
                axis.Min(), axis.Max(), axis.step);
  return buffer;
}

}  // namespace

std::vector<CsvLine> SplitCsv(std::string_view text) {
  std::vector<CsvLine> lines;
  int line_number = 0;
  while (!text.empty()) {
    ++line_number;
    const size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
    if (Trim(line).empty()) continue;
    CsvLine parsed{line_number, {}};
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      parsed.fields.push_back(Trim(line.substr(start, comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    lines.push_back(std::move(parsed));
  }
  return lines;
}

std::expected<double, std::string> ParseNumber(std::string_view field) {
  if (field.empty()) return std::unexpected(std::string("an empty field"));
  const char* begin = field.data();
  const char* end = begin + field.size();
  // from_chars does not accept a leading plus, so skip one; but not before a minus, or
  // "+-1" would parse as -1.
  if (*begin == '+' && !(end - begin > 1 && begin[1] == '-')) ++begin;
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    return std::unexpected("'" + std::string(field) + "'");
  return value;
}

std::expected<std::vector<double>, Error> ParseGrid(std::string_view file, std::string_view text,
                                                    const GridLayout& layout) {
  const std::vector<CsvLine> lines = SplitCsv(text);
  if (lines.empty()) return std::unexpected(At(file, 1, "expected a header line, found an empty file"));

  // Header: "row|column,breakpoints..." or "row,name,name...".
  const CsvLine& header = lines.front();
  const std::string expected_corner =
      layout.IsTwoDimensional()
          ? std::string(layout.row_variable) + "|" + std::string(layout.column_variable)
          : std::string(layout.row_variable);
  if (header.fields.front() != expected_corner)
    return std::unexpected(At(file, header.line_number,
                              "expected header cell '" + expected_corner + "', found '" +
                                  std::string(header.fields.front()) + "'"));
  const int columns = layout.ColumnCount();
  if (static_cast<int>(header.fields.size()) != columns + 1)
    return std::unexpected(At(file, header.line_number,
                              "expected " + std::to_string(columns + 1) + " header fields, found " +
                                  std::to_string(header.fields.size())));
  for (int c = 0; c < columns; ++c) {
    const std::string_view cell = header.fields[c + 1];
    if (layout.IsTwoDimensional()) {
      auto value = ParseNumber(cell);
      if (!value || !SameBreakpoint(*value, layout.column_axis.Breakpoint(c)))
        return std::unexpected(
            At(file, header.line_number,
               "expected column breakpoint " + std::to_string(layout.column_axis.Breakpoint(c)) +
                   " (" + std::string(layout.column_variable) + ", " +
                   DescribeAxis(layout.column_axis) + "), found '" + std::string(cell) + "'"));
    } else if (cell != layout.column_names[c]) {
      return std::unexpected(At(file, header.line_number,
                                "expected column '" + std::string(layout.column_names[c]) +
                                    "', found '" + std::string(cell) + "'"));
    }
  }

  // Data lines: one per row breakpoint, in order.
  const int rows = layout.row_axis.Count();
  if (static_cast<int>(lines.size()) - 1 != rows) {
    const int line = lines.back().line_number + (static_cast<int>(lines.size()) - 1 < rows ? 1 : 0);
    return std::unexpected(At(file, line,
                              "expected " + std::to_string(rows) + " data lines (" +
                                  std::string(layout.row_variable) + ", " +
                                  DescribeAxis(layout.row_axis) + "), found " +
                                  std::to_string(lines.size() - 1)));
  }
  std::vector<double> values;
  values.reserve(static_cast<size_t>(rows) * columns);
  for (int r = 0; r < rows; ++r) {
    const CsvLine& line = lines[r + 1];
    if (static_cast<int>(line.fields.size()) != columns + 1)
      return std::unexpected(At(file, line.line_number,
                                "expected " + std::to_string(columns + 1) +
                                    " fields (breakpoint and " + std::to_string(columns) +
                                    " values), found " + std::to_string(line.fields.size())));
    auto breakpoint = ParseNumber(line.fields[0]);
    if (!breakpoint || !SameBreakpoint(*breakpoint, layout.row_axis.Breakpoint(r)))
      return std::unexpected(At(file, line.line_number,
                                "expected row breakpoint " +
                                    std::to_string(layout.row_axis.Breakpoint(r)) + " (" +
                                    std::string(layout.row_variable) + "), found '" +
                                    std::string(line.fields[0]) + "'"));
    for (int c = 0; c < columns; ++c) {
      auto value = ParseNumber(line.fields[c + 1]);
      if (!value)
        return std::unexpected(At(file, line.line_number,
                                  "expected a finite number in column " + std::to_string(c + 2) +
                                      ", found " + value.error()));
      values.push_back(*value);
    }
  }
  return values;
}

std::expected<void, Error> ReadNamedValues(std::string_view file, std::string_view text, NamedValues& values,
                                           std::size_t min_fields, std::string_view ignored_prefix) {
  const auto at = [&](int line, const std::string& what) {
    return std::unexpected(Error{std::string(file) + ":" + std::to_string(line) + ": " + what});
  };
  const std::vector<CsvLine> lines = SplitCsv(text);
  if (lines.empty()) return at(1, "expected a header line, found an empty file");
  const auto& header = lines.front().fields;
  if (header.size() != 4 || header[0] != "name" || header[1] != "value" || header[2] != "unit" ||
      header[3] != "source")
    return at(lines.front().line_number, "expected header 'name,value,unit,source'");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const CsvLine& line = lines[i];
    if (line.fields.size() < min_fields)
      return at(line.line_number, "expected at least " + std::to_string(min_fields) +
                                      " fields (name, value, unit" + (min_fields > 3 ? ", source" : "") +
                                      "), found " + std::to_string(line.fields.size()));
    const std::string_view name = line.fields[0];
    const auto slot = values.find(name);
    if (slot == values.end() && !ignored_prefix.empty() && name.starts_with(ignored_prefix)) continue;
    if (slot == values.end()) return at(line.line_number, "unknown name '" + std::string(name) + "'");
    if (slot->second.seen) return at(line.line_number, "'" + std::string(name) + "' given twice");
    const auto value = ParseNumber(line.fields[1]);
    if (!value)
      return at(line.line_number, "expected a finite number for '" + std::string(name) + "', found " + value.error());
    if (line.fields[2] != slot->second.unit)
      return at(line.line_number, "expected unit '" + std::string(slot->second.unit) + "' for '" +
                                      std::string(name) + "', found '" + std::string(line.fields[2]) + "'");
    if (slot->second.destination != nullptr) *slot->second.destination = *value;
    slot->second.seen = true;
  }
  for (const auto& [name, slot] : values)
    if (slot.destination != nullptr && !slot.seen) return at(lines.back().line_number + 1, "missing '" + name + "'");
  return {};
}

}  // namespace sortie::tables

// Parsing of the tabulated data files (CSV) into look-up tables, at load time only.
// Every failure names the file, the line and what was expected there, so a malformed
// file never yields half a model. Pure functions; any thread may call them.
#pragma once

#include <expected>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "shared/common/error.h"
#include "shared/tables/lookup.h"

namespace sortie::tables {

// One line of a CSV file, split at commas (the data files have no quoting).
struct CsvLine {
  int line_number = 0;  // 1-based, as an editor shows it
  std::vector<std::string_view> fields;
};

// Splits `text` into non-empty lines of comma-separated fields. Trailing carriage
// returns are dropped. Fields view into `text`, which must outlive the result.
std::vector<CsvLine> SplitCsv(std::string_view text);

// Parses a whole field as a finite number, or says what it found.
std::expected<double, std::string> ParseNumber(std::string_view field);

// Where one named value of a "name,value,unit,source" file goes, and the unit it must be
// given in. A null destination is a name the file may hold that the reader does not use.
struct NamedValue {
  double* destination = nullptr;
  std::string_view unit;
  bool seen = false;  // set by ReadNamedValues
};
using NamedValues = std::map<std::string, NamedValue, std::less<>>;

// Reads a "name,value,unit,source" file (the source being the rest of the line) into
// `values`. Rows need at least `min_fields` fields (3: the source may be left out; 4: it
// may not). Names beginning with `ignored_prefix` (when not empty) that `values` does not
// hold are skipped. Fails naming file and line: a wrong header, too few fields, an
// unknown name, a name given twice, a value that is not a finite number, a wrong unit, or
// a name with a destination missing from the file.
std::expected<void, Error> ReadNamedValues(std::string_view file, std::string_view text, NamedValues& values,
                                           std::size_t min_fields, std::string_view ignored_prefix = {});

// The shape a table file must have: the header names the row variable (and, for 2-D
// tables, the column variable as "row|column"), then the column breakpoints or the
// column names; each data line starts with its row breakpoint.
struct GridLayout {
  std::string_view row_variable;
  UniformAxis row_axis;
  // 2-D tables: the column variable and its breakpoints.
  std::string_view column_variable;
  UniformAxis column_axis;
  // 1-D tables: the names of the value columns (e.g. "cz0", or the nine damping names).
  std::vector<std::string_view> column_names;

  bool IsTwoDimensional() const { return !column_variable.empty(); }
  int ColumnCount() const {
    return IsTwoDimensional() ? column_axis.Count() : static_cast<int>(column_names.size());
  }
};

// Parses a table file against its expected layout; returns the values row-major
// (rows x ColumnCount()). Errors read "<file>:<line>: <what was expected>, found <what>".
std::expected<std::vector<double>, Error> ParseGrid(std::string_view file_name,
                                                    std::string_view text,
                                                    const GridLayout& layout);

// Parses a table file into a fixed-size table whose shape matches the layout.
template <int kRows, int kColumns>
std::expected<void, Error> ParseTableInto(std::string_view file_name, std::string_view text,
                                          const GridLayout& layout, Table2D<kRows, kColumns>& out) {
  auto grid = ParseGrid(file_name, text, layout);
  if (!grid) return std::unexpected(grid.error());
  out.row_axis = layout.row_axis;
  out.column_axis = layout.column_axis;
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kColumns; ++c) out.values[r][c] = (*grid)[r * kColumns + c];
  return {};
}

template <int kRows, int kColumns>
std::expected<void, Error> ParseTableInto(std::string_view file_name, std::string_view text,
                                          const GridLayout& layout, Table1D<kRows, kColumns>& out) {
  auto grid = ParseGrid(file_name, text, layout);
  if (!grid) return std::unexpected(grid.error());
  out.axis = layout.row_axis;
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kColumns; ++c) out.values[r][c] = (*grid)[r * kColumns + c];
  return {};
}

}  // namespace sortie::tables

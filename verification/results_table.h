// One results table of a verification study: a CSV (one row per run) and the same
// table in Markdown, both under verification/results/, with the command that made them.
#pragma once

#include <string>
#include <vector>

namespace magchain::verification {

/// The fields of one line of a results CSV (unquoted; a trailing empty field is dropped).
std::vector<std::string> split_csv_line(const std::string& line);

class ResultsTable {
public:
  ResultsTable(std::string name, std::vector<std::string> columns);
  /// Appends a row; values are formatted with `precision` significant digits.
  void add_row(const std::vector<std::string>& values);
  static std::string number(double value, int precision = 6);
  /// A study that runs some of its cases (--only, or a stopped run) names the columns
  /// that identify a case: rows of this variant already in the CSV whose key is not
  /// among the new rows are then kept in place, and a new row replaces the old one.
  void keep_other_cases(std::vector<std::string> key_columns) {
    key_columns_ = std::move(key_columns);
  }
  /// Writes DIR/NAME.csv and DIR/NAME.md (title, command, notes, table). Drivers rewrite it
  /// after each finished run, so a long study that is stopped keeps its finished rows.
  /// With a "quick" column, the rows of the other variant already in the CSV are kept,
  /// so the full and the --quick rows of a study live in one table.
  void write(const std::string& directory, const std::string& title, const std::string& command,
             const std::string& notes) const;

private:
  std::string name_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::string> key_columns_;
};

} // namespace magchain::verification

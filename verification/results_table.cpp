#include "results_table.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace magchain::verification {

ResultsTable::ResultsTable(std::string name, std::vector<std::string> columns)
    : name_(std::move(name)), columns_(std::move(columns)) {}

void ResultsTable::add_row(const std::vector<std::string>& values) {
  if (values.size() != columns_.size())
    throw std::logic_error("ResultsTable " + name_ + ": wrong number of values");
  for (const auto& value : values)
    if (value.find_first_of(",\n") != std::string::npos) // the CSV is not quoted
      throw std::logic_error("ResultsTable " + name_ +
                             ": a value contains a comma or a line "
                             "break: '" +
                             value + "'");
  rows_.push_back(values);
}

std::string ResultsTable::number(double value, int precision) {
  if (std::isnan(value))
    return "nan";
  if (std::isinf(value))
    return value > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(precision);
  s << value;
  return s.str();
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> values;
  std::stringstream s(line);
  std::string value;
  while (std::getline(s, value, ','))
    values.push_back(value);
  return values;
}

void ResultsTable::write(const std::string& directory, const std::string& title,
                         const std::string& command, const std::string& notes) const {
  std::filesystem::create_directories(directory);
  const std::string csv_path = directory + "/" + name_ + ".csv";
  // A table with a "quick" column holds both variants: keep the existing rows of the
  // other variant (same columns), replace those of this one.
  std::vector<std::vector<std::string>> rows = rows_;
  const auto quick_column = std::find(columns_.begin(), columns_.end(), "quick");
  // A row of the existing CSV that does not split into the columns (edited by hand) would be
  // lost by the rewrite: refuse it.
  auto check_row = [&](const std::vector<std::string>& values, const std::string& line) {
    if (values.size() != columns_.size())
      throw std::runtime_error(csv_path + ": a row has " + std::to_string(values.size()) +
                               " fields where the header has " + std::to_string(columns_.size()) +
                               ", not rewritten: " + line);
  };
  std::vector<std::size_t> key;
  for (const auto& name : key_columns_) {
    const auto column = std::find(columns_.begin(), columns_.end(), name);
    if (column == columns_.end())
      throw std::logic_error("ResultsTable " + name_ + ": no key column " + name);
    key.push_back(column - columns_.begin());
  }
  auto same_case = [&](const std::vector<std::string>& a, const std::vector<std::string>& b) {
    for (std::size_t k : key)
      if (a[k] != b[k])
        return false;
    return true;
  };
  if (!key.empty()) {
    // The same variant's rows of cases not run now stay, in their order; reruns replace.
    const std::size_t q =
        quick_column != columns_.end() ? std::size_t(quick_column - columns_.begin()) : 0;
    std::ifstream existing(csv_path);
    std::string line;
    if (std::getline(existing, line) && split_csv_line(line) == columns_ && !rows_.empty()) {
      std::vector<std::vector<std::string>> merged, fresh = rows_;
      while (std::getline(existing, line)) {
        auto values = split_csv_line(line);
        check_row(values, line);
        if (quick_column != columns_.end() && values[q] != rows_.front()[q])
          continue;
        const auto rerun = std::find_if(fresh.begin(), fresh.end(),
                                        [&](const auto& row) { return same_case(row, values); });
        if (rerun != fresh.end()) {
          merged.push_back(*rerun);
          fresh.erase(rerun);
        } else {
          merged.push_back(values);
        }
      }
      merged.insert(merged.end(), fresh.begin(), fresh.end());
      rows = merged;
    }
  }
  if (quick_column != columns_.end() && !rows_.empty()) {
    const std::size_t q = quick_column - columns_.begin();
    const std::string this_variant = rows_.front()[q];
    std::ifstream existing(csv_path);
    std::string line;
    if (std::getline(existing, line) && split_csv_line(line) == columns_) {
      std::vector<std::vector<std::string>> kept;
      while (std::getline(existing, line)) {
        auto values = split_csv_line(line);
        check_row(values, line);
        if (values[q] != this_variant)
          kept.push_back(values);
      }
      if (this_variant == "1") // full rows first, then the quick ones
        rows.insert(rows.begin(), kept.begin(), kept.end());
      else
        rows.insert(rows.end(), kept.begin(), kept.end());
    }
  }
  std::ofstream csv(csv_path);
  for (std::size_t c = 0; c < columns_.size(); ++c)
    csv << (c ? "," : "") << columns_[c];
  csv << "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c)
      csv << (c ? "," : "") << row[c];
    csv << "\n";
  }
  std::ofstream md(directory + "/" + name_ + ".md");
  md << "# " << title << "\n\n";
  if (quick_column != columns_.end()) {
    std::string full = command;
    const auto flag = full.find(" --quick");
    if (flag != std::string::npos)
      full.erase(flag, 8);
    md << "Produced by `" << full << "` (rows with quick = 0) and `" << full
       << " --quick` (quick = 1).\n\n";
  } else {
    md << "Produced by `" << command << "`.\n\n";
  }
  md << notes << "\n\n|";
  for (const auto& column : columns_)
    md << " " << column << " |";
  md << "\n|";
  for (std::size_t c = 0; c < columns_.size(); ++c)
    md << "---|";
  md << "\n";
  for (const auto& row : rows) {
    md << "|";
    for (const auto& value : row)
      md << " " << value << " |";
    md << "\n";
  }
}

} // namespace magchain::verification

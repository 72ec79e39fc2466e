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

namespace {
std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> values;
  std::stringstream s(line);
  std::string value;
  while (std::getline(s, value, ','))
    values.push_back(value);
  return values;
}
} // namespace

void ResultsTable::write(const std::string& directory, const std::string& title,
                         const std::string& command, const std::string& notes) const {
  std::filesystem::create_directories(directory);
  const std::string csv_path = directory + "/" + name_ + ".csv";
  // A table with a "quick" column holds both variants: keep the existing rows of the
  // other variant (same columns), replace those of this one.
  std::vector<std::vector<std::string>> rows = rows_;
  const auto quick_column = std::find(columns_.begin(), columns_.end(), "quick");
  if (quick_column != columns_.end() && !rows_.empty()) {
    const std::size_t q = quick_column - columns_.begin();
    const std::string this_variant = rows_.front()[q];
    std::ifstream existing(csv_path);
    std::string line;
    if (std::getline(existing, line) && split_csv_line(line) == columns_) {
      std::vector<std::vector<std::string>> kept;
      while (std::getline(existing, line)) {
        auto values = split_csv_line(line);
        if (values.size() == columns_.size() && values[q] != this_variant)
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

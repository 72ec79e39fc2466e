// The verification tables keep what a partial rerun did not redo: the other variant's
// rows (quick/full) and, for studies that name their cases, the same variant's other
// cases in place. A lost row would be a committed result no command reproduces.
#include "verification/results_table.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {
using magchain::verification::ResultsTable;

std::vector<std::string> csv_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

TEST(ResultsTable, PartialRerunReplacesItsCasesAndKeepsTheOthers) {
  const std::string directory =
      (std::filesystem::temp_directory_path() / "magchain_results_table_test").string();
  std::filesystem::remove_all(directory);
  const std::vector<std::string> columns = {"case", "value", "quick"};
  {
    ResultsTable full("t", columns);
    full.add_row({"a", "1", "0"});
    full.add_row({"b", "2", "0"});
    full.write(directory, "title", "cmd", "notes");
    ResultsTable quick("t", columns);
    quick.add_row({"a", "10", "1"});
    quick.write(directory, "title", "cmd --quick", "notes");
  }
  ResultsTable rerun("t", columns);
  rerun.keep_other_cases({"case"});
  rerun.add_row({"c", "3", "0"});
  rerun.add_row({"b", "20", "0"});
  rerun.write(directory, "title", "cmd", "notes");
  const std::vector<std::string> expected = {"case,value,quick", "a,1,0", "b,20,0", "c,3,0",
                                             "a,10,1"};
  EXPECT_EQ(csv_lines(directory + "/t.csv"), expected);

  // Without case keys a rerun of one variant replaces all of that variant's rows.
  ResultsTable whole("t", columns);
  whole.add_row({"d", "4", "0"});
  whole.write(directory, "title", "cmd", "notes");
  const std::vector<std::string> replaced = {"case,value,quick", "d,4,0", "a,10,1"};
  EXPECT_EQ(csv_lines(directory + "/t.csv"), replaced);
  std::filesystem::remove_all(directory);
}

} // namespace

TEST(ResultsTable, ValuesThatWouldBreakTheCsvAreRejectedAndMalformedRowsNotDropped) {
  // The CSV is not quoted: a comma inside a value splits its row, and the next rewrite used
  // to drop the row silently (a viscous-step label "(monolithic, explicit shift)" lost two
  // committed Table 1 rows). Such a value is refused when added, and a CSV that already has
  // a row of the wrong width is refused, not rewritten without it.
  const std::string directory =
      (std::filesystem::temp_directory_path() / "magchain_results_table_malformed").string();
  std::filesystem::remove_all(directory);
  ResultsTable table("t", {"case", "value", "quick"});
  EXPECT_THROW(table.add_row({"a, b", "1", "0"}), std::logic_error);
  EXPECT_THROW(table.add_row({"a", "1\n2", "0"}), std::logic_error);
  std::filesystem::create_directories(directory);
  {
    std::ofstream csv(directory + "/t.csv");
    csv << "case,value,quick\nold,1,1\nbroken,label,2,1\n";
  }
  table.add_row({"new", "3", "0"});
  EXPECT_THROW(table.write(directory, "T", "cmd", "notes"), std::runtime_error);
  const auto lines = csv_lines(directory + "/t.csv");
  ASSERT_EQ(lines.size(), 3u); // untouched
  EXPECT_EQ(lines[2], "broken,label,2,1");
  std::filesystem::remove_all(directory);
}

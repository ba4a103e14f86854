// CSV writing (RFC 4180 quoting) and a strict reader that reports line and column of bad fields.
// Numbers are written with 17 significant digits trimmed ("%.17g"), so files are byte-identical
// across runs; NaN is written as an empty field.
#pragma once

#include <string>
#include <vector>

namespace ttlab::experiments {

std::string csvEscape(const std::string& field);
std::string formatNumber(double value);  // shortest round-trip form; NaN -> ""

class CsvWriter {
 public:
  void header(const std::vector<std::string>& columns);
  void row(const std::vector<std::string>& fields);
  const std::string& str() const { return out_; }

 private:
  std::string out_;
  std::size_t width_ = 0;
};

struct CsvTable {
  std::string source;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_lines;  // 1-based file line of each row

  int column(const std::string& name) const;  // -1 if absent
};

// Parses CSV text; ragged rows are a std::runtime_error "<source>:<line>: expected N fields, got M".
CsvTable parseCsv(const std::string& text, const std::string& source);
CsvTable readCsvFile(const std::string& path);

// Parses field `col` of row `r` as a finite double, or throws
// "<source>:<line>:<col+1>: column '<name>': expected a number, got "<text>"".
double csvNumber(const CsvTable& table, std::size_t r, int col);

}  // namespace ttlab::experiments

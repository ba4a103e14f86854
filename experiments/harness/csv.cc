#include "experiments/harness/csv.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "experiments/harness/atomic_file.h"
#include "experiments/harness/params.h"

namespace ttlab::experiments {

std::string csvEscape(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string formatNumber(double value) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

void CsvWriter::header(const std::vector<std::string>& columns) {
  width_ = columns.size();
  row(columns);
}

void CsvWriter::row(const std::vector<std::string>& fields) {
  if (width_ != 0 && fields.size() != width_) {
    throw std::logic_error("CsvWriter::row: " + std::to_string(fields.size()) +
                           " fields, expected " + std::to_string(width_));
  }
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) out_ += ',';
    out_ += csvEscape(fields[i]);
  }
  out_ += '\n';
}

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

CsvTable parseCsv(const std::string& text, const std::string& source) {
  CsvTable table;
  table.source = source;
  std::vector<std::string> fields;
  std::string field;
  bool in_quotes = false;
  bool any = false;
  int line = 1;
  int record_line = 1;
  auto endRecord = [&] {
    fields.push_back(field);
    field.clear();
    const bool blank = fields.size() == 1 && fields[0].empty() && !any;
    if (!blank) {
      if (table.header.empty()) {
        table.header = fields;
      } else {
        if (fields.size() != table.header.size()) {
          throw std::runtime_error(source + ":" + std::to_string(record_line) + ": expected " +
                                   std::to_string(table.header.size()) + " fields, got " +
                                   std::to_string(fields.size()));
        }
        table.rows.push_back(fields);
        table.row_lines.push_back(record_line);
      }
    }
    fields.clear();
    any = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    switch (c) {
      case '"':
        in_quotes = true;
        any = true;
        break;
      case ',':
        fields.push_back(field);
        field.clear();
        any = true;
        break;
      case '\r':
        break;
      case '\n':
        endRecord();
        ++line;
        record_line = line;
        break;
      default:
        field += c;
        any = true;
    }
  }
  if (in_quotes) {
    throw std::runtime_error(source + ":" + std::to_string(record_line) + ": unterminated quote");
  }
  if (!field.empty() || !fields.empty() || any) endRecord();
  if (table.header.empty()) throw std::runtime_error(source + ": empty CSV (no header)");
  return table;
}

CsvTable readCsvFile(const std::string& path) { return parseCsv(readFile(path), path); }

double csvNumber(const CsvTable& table, std::size_t r, int col) {
  const std::string& text = table.rows.at(r).at(static_cast<std::size_t>(col));
  double value = 0.0;
  if (!parseNumber(text, &value)) {
    throw std::runtime_error(table.source + ":" + std::to_string(table.row_lines.at(r)) + ":" +
                             std::to_string(col + 1) + ": column '" +
                             table.header[static_cast<std::size_t>(col)] +
                             "': expected a number, got \"" + text + "\"");
  }
  return value;
}

}  // namespace ttlab::experiments

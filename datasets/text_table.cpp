#include "datasets/text_table.h"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "slam/core/error.h"

namespace tessera::datasets {

std::vector<TextRow> readTextTable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path, "cannot open file (missing or unreadable)");
  std::vector<TextRow> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::size_t first = line.find_first_not_of(" \t\r,");
    if (first == std::string::npos || line[first] == '#') continue;
    TextRow row;
    row.line = number;
    std::string field;
    for (std::size_t i = first; i <= line.size(); ++i) {
      const char c = i < line.size() ? line[i] : ' ';
      if (c == ' ' || c == '\t' || c == ',' || c == '\r') {
        if (!field.empty()) row.fields.push_back(std::move(field));
        field.clear();
      } else {
        field.push_back(c);
      }
    }
    rows.push_back(std::move(row));
  }
  if (in.bad()) throw core::InputError(path, "read error");
  return rows;
}

double parseDouble(const std::string& field, const std::string& where, int column) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end == field.c_str() || *end != '\0') {
    throw core::InputError(where, "column " + std::to_string(column) + " is not a number: '" +
                                      field + "'");
  }
  return v;
}

}  // namespace tessera::datasets

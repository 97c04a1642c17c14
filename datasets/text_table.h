#pragma once
// The whitespace tables of the TUM layout (rgb.txt, depth.txt, groundtruth.txt, association
// files), read with the TUM scripts' tokenisation: commas and tabs are spaces, '#' starts a
// comment line, blank lines are ignored.
#include <string>
#include <vector>

namespace tessera::datasets {

struct TextRow {
  int line = 0;  ///< 1-based line number in the file, for error messages
  std::vector<std::string> fields;
};

/// Reads every non-comment, non-blank line. Throws core::InputError if the file cannot be read.
std::vector<TextRow> readTextTable(const std::string& path);

/// Parses a float64 field completely ("1.5x" is an error). `where` is "file:line"; column is
/// 1-based and only used in the message.
double parseDouble(const std::string& field, const std::string& where, int column);

}  // namespace tessera::datasets

#include "datasets/image_list.h"

#include <cmath>

#include "datasets/text_table.h"
#include "datasets/tum_trajectory.h"
#include "slam/core/error.h"

namespace tessera::datasets {

namespace {

double parseStamp(const std::string& field, const std::string& where, int column) {
  const double t = parseDouble(field, where, column);
  if (!std::isfinite(t)) {
    throw core::InputError(where, "column " + std::to_string(column) + " is not a finite stamp");
  }
  return t;
}

// `previous_line` == 0 means there is no previous entry.
void requireIncreasing(double stamp, double previous, int previous_line, const std::string& where,
                       const char* what) {
  if (previous_line == 0 || stamp > previous) return;
  throw core::InputError(where, std::string(what) + " " + formatStamp(stamp) +
                                    (stamp == previous ? " repeats" : " is smaller than") +
                                    " the stamp of line " + std::to_string(previous_line) +
                                    " (stamps must be sorted and unique)");
}

}  // namespace

std::vector<ImageListEntry> readImageList(const std::string& path) {
  const std::vector<TextRow> rows = readTextTable(path);
  std::vector<ImageListEntry> entries;
  entries.reserve(rows.size());
  for (const TextRow& row : rows) {
    const std::string where = path + ":" + std::to_string(row.line);
    if (row.fields.size() != 2) {
      throw core::InputError(where, "expected 2 columns (timestamp filename), found " +
                                        std::to_string(row.fields.size()));
    }
    ImageListEntry e{parseStamp(row.fields[0], where, 1), row.fields[1], row.line};
    if (!entries.empty()) {
      requireIncreasing(e.stamp, entries.back().stamp, entries.back().line, where, "stamp");
    }
    entries.push_back(std::move(e));
  }
  if (entries.empty()) throw core::InputError(path, "no images listed (empty list)");
  return entries;
}

std::vector<AssociationEntry> readAssociationFile(const std::string& path) {
  const std::vector<TextRow> rows = readTextTable(path);
  std::vector<AssociationEntry> entries;
  entries.reserve(rows.size());
  for (const TextRow& row : rows) {
    const std::string where = path + ":" + std::to_string(row.line);
    if (row.fields.size() != 4) {
      throw core::InputError(where,
                             "expected 4 columns (t_rgb rgb_file t_depth depth_file), found " +
                                 std::to_string(row.fields.size()));
    }
    AssociationEntry e;
    e.rgb = {parseStamp(row.fields[0], where, 1), row.fields[1], row.line};
    e.depth = {parseStamp(row.fields[2], where, 3), row.fields[3], row.line};
    if (!entries.empty()) {
      requireIncreasing(e.rgb.stamp, entries.back().rgb.stamp, entries.back().rgb.line, where,
                        "rgb stamp");
    }
    entries.push_back(std::move(e));
  }
  if (entries.empty()) throw core::InputError(path, "no rows in association file (empty)");
  return entries;
}

}  // namespace tessera::datasets

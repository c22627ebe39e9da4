#include "mortonplan/eval/detail/text_table.hpp"

#include <algorithm>
#include <cassert>

namespace mortonplan::detail {

std::vector<TableColumn> fitted_columns(std::size_t count) {
  std::vector<TableColumn> columns(count);
  for (std::size_t i = 1; i < count; ++i) columns[i].gap = "  ";
  return columns;
}

std::string format_table(std::span<const TableColumn> columns, std::span<const std::vector<std::string>> rows) {
  std::vector<std::size_t> width(columns.size());
  for (std::size_t i = 0; i < columns.size(); ++i) width[i] = columns[i].width;
  for (const auto& row : rows) {
    assert(row.size() <= columns.size());
    for (std::size_t i = 0; i < row.size(); ++i)
      if (columns[i].fit) width[i] = std::max(width[i], row[i].size());
  }
  std::string out;
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      const std::string pad(width[i] > row[i].size() ? width[i] - row[i].size() : 0, ' ');
      out += columns[i].gap;
      out += columns[i].align == TableColumn::Align::Left ? row[i] + pad : pad + row[i];
    }
    out += '\n';
  }
  return out;
}

}  // namespace mortonplan::detail

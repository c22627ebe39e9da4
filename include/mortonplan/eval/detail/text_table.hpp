#pragma once
// Plain-text tables for the summaries of `bench` and `profile` (internal to the eval area).
// Widths are counted in bytes, as printf's field widths are.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace mortonplan::detail {

struct TableColumn {
  enum class Align { Left, Right };
  Align align = Align::Left;
  std::size_t width = 0;  ///< minimum width [bytes]
  /// true: the column is as wide as its widest cell (at least `width`); false: it stays `width`
  /// wide and a longer cell overflows its own row only (printf's "%*s").
  bool fit = true;
  std::string gap;  ///< printed before the column's cells ("" for the first column)
};

/// Left-aligned columns as wide as their widest cells, two spaces apart.
std::vector<TableColumn> fitted_columns(std::size_t count);

/// The rows (a header is a row like the others) as text, one line each ending in '\n'; every cell
/// is padded to its column's width with spaces (after it when left-aligned, before it when
/// right-aligned), also the last one. Precondition: no row has more cells than there are columns.
std::string format_table(std::span<const TableColumn> columns, std::span<const std::vector<std::string>> rows);

}  // namespace mortonplan::detail

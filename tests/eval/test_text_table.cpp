#include <gtest/gtest.h>

#include "mortonplan/eval/detail/text_table.hpp"

namespace mortonplan {
namespace {

using detail::TableColumn;
using Rows = std::vector<std::vector<std::string>>;

TEST(TextTable, FittedColumnsPadEveryCell) {
  const Rows rows{{"config", "a"}, {"l100", "1.25x"}};
  EXPECT_EQ(detail::format_table(detail::fitted_columns(2), rows), "config  a    \nl100    1.25x\n");
}

TEST(TextTable, FixedWidthsOverflowTheirRowOnlyLikePrintf) {
  const std::vector<TableColumn> cols{{TableColumn::Align::Left, 4, false, ""},
                                      {TableColumn::Align::Right, 3, false, " "}};
  const Rows rows{{"ab", "1"}, {"abcdef", "12345"}, {"x", "12"}};
  EXPECT_EQ(detail::format_table(cols, rows), "ab     1\nabcdef 12345\nx     12\n");
}

TEST(TextTable, FitKeepsTheMinimumWidth) {
  const std::vector<TableColumn> cols{{TableColumn::Align::Right, 5, true, ""},
                                      {TableColumn::Align::Left, 0, true, "|"}};
  EXPECT_EQ(detail::format_table(cols, Rows{{"1", "a"}, {"22", "bb"}}), "    1|a \n   22|bb\n");
  EXPECT_EQ(detail::format_table(cols, Rows{}), "");
}

}  // namespace
}  // namespace mortonplan

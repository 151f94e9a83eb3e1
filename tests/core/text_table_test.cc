#include "core/text_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace uwb::core {
namespace {

TEST(FormatFixed, RoundsToTheDigitsAndNamesMissingValues) {
  EXPECT_EQ(FormatFixed(2.345678, 2), "2.35");
  EXPECT_EQ(FormatFixed(-0.0004, 3), "0.000");
  EXPECT_EQ(FormatFixed(NAN, 2), "-");
  EXPECT_EQ(FormatFixed(INFINITY, 2, ""), "");
}

TEST(FormatTextTable, PadsEveryColumnToItsWidestCell) {
  // A zone name longer than any header (the warehouse's west_cross_aisle) must not shift the columns after it.
  const std::string t = FormatTextTable({{"layout", "zone", "cells", "p95 (m)"},
                                         {"wall_6", "(floor)", "1538", "16.34"},
                                         {"wall_6", "west_cross_aisle", "144", "1.46"}},
                                        2);
  EXPECT_EQ(t,
            "layout  zone              cells  p95 (m)\n"
            "wall_6  (floor)            1538    16.34\n"
            "wall_6  west_cross_aisle    144     1.46\n");
}

TEST(FormatTextTable, PadsShortRowsAndTrimsTrailingSpace) {
  EXPECT_EQ(FormatTextTable({{"a", "bb"}, {"ccc"}}, 2), "a    bb\nccc\n");
}

}  // namespace
}  // namespace uwb::core

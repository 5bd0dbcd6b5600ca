#include "blackboard/symbols.h"

#include <gtest/gtest.h>

namespace ipem::blackboard {
namespace {

TEST(SymbolTable, InternsCaseInsensitively) {
  SymbolTable table;
  const Symbol a = table.intern("On-Table");
  EXPECT_EQ(a, table.intern("on-table"));
  EXPECT_EQ(a, table.intern("ON-TABLE"));
  EXPECT_EQ(table.name(a), "on-table");
  EXPECT_NE(a, table.intern("clear"));
  EXPECT_EQ(table.size(), 2u);
}

TEST(SymbolTable, FindDoesNotIntern) {
  SymbolTable table;
  EXPECT_FALSE(table.find("x").has_value());
  EXPECT_EQ(table.size(), 0u);
  const Symbol x = table.intern("X");
  ASSERT_TRUE(table.find("x").has_value());
  EXPECT_EQ(*table.find("x"), x);
}

}  // namespace
}  // namespace ipem::blackboard

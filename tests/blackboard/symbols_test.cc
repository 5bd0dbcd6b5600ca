#include "blackboard/symbols.h"

#include <gtest/gtest.h>

namespace ipem::blackboard {
namespace {

TEST(SymbolTable, InternsCaseInsensitively) {
  SymbolTable table;
  const Symbol a = table.intern("On-Table");
  EXPECT_EQ(a, table.intern("on-table"));
  EXPECT_EQ(a, table.intern("ON-TABLE"));
  EXPECT_EQ(table.name(a), "On-Table");  // the first spelling, until declared
  EXPECT_EQ(table.key(a), "on-table");
  EXPECT_NE(a, table.intern("clear"));
  EXPECT_EQ(table.size(), 2u);
}

// The IPC 2020 verifier compares names as written, so output spells a name
// as its declaration does, whatever was written before it: a variable `?a`
// of the domain does not respell the problem's object `A`.
TEST(SymbolTable, TheFirstDeclarationSpellsTheName) {
  SymbolTable table;
  const Symbol a = table.intern("a");
  EXPECT_EQ(table.name(a), "a");
  EXPECT_EQ(table.declare("A"), a);
  EXPECT_EQ(table.name(a), "A");
  EXPECT_EQ(table.declare("a"), a);  // a second declaration spells nothing
  table.intern("a");
  EXPECT_EQ(table.name(a), "A");
  EXPECT_EQ(table.key(a), "a");
  const Symbol fresh = table.declare("GroundStation2");
  EXPECT_EQ(table.name(fresh), "GroundStation2");
  EXPECT_EQ(*table.find("groundstation2"), fresh);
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

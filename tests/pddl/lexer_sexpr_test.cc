#include <gtest/gtest.h>

#include <string>

#include "pddl/diagnostic.h"
#include "pddl/lexer.h"
#include "pddl/sexpr.h"
#include "test_support.h"

namespace ipem::pddl {
namespace {

using testing::read_error_of;

TEST(Lexer, SplitsParenthesesAtomsAndKeepsPositions) {
  Lexer lexer("(define ; a comment (with parens)\n\t(:domain ?x-1))", "f.pddl");
  struct Expected {
    Token::Kind kind;
    std::string text;
    std::uint32_t line, column;
  };
  const Expected expected[] = {
      {Token::Kind::kOpen, "(", 1, 1},     {Token::Kind::kAtom, "define", 1, 2},
      {Token::Kind::kOpen, "(", 2, 2},     {Token::Kind::kAtom, ":domain", 2, 3},
      {Token::Kind::kAtom, "?x-1", 2, 11}, {Token::Kind::kClose, ")", 2, 15},
      {Token::Kind::kClose, ")", 2, 16},   {Token::Kind::kEnd, "", 2, 17},
  };
  for (const Expected& e : expected) {
    const Token t = lexer.next();
    EXPECT_EQ(t.kind, e.kind) << e.text;
    EXPECT_EQ(std::string(t.text), e.text);
    EXPECT_EQ(t.position.line, e.line) << e.text;
    EXPECT_EQ(t.position.column, e.column) << e.text;
  }
  EXPECT_EQ(lexer.next().kind, Token::Kind::kEnd);  // and stays there
}

TEST(Lexer, RefusesControlBytes) {
  const std::string text = std::string("(define\n  x") + '\x01' + ")";
  EXPECT_EQ(read_error_of([&] {
              Lexer lexer(text, "bin.pddl");
              while (lexer.next().kind != Token::Kind::kEnd) {
              }
            }),
            "bin.pddl:2:4: unexpected byte 0x01 (not a PDDL text file?)");
}

TEST(Sexpr, BuildsTreeWithPositions) {
  const Node root = parse_document("(a (b c)\n ())", "f");
  ASSERT_TRUE(root.is_list());
  ASSERT_EQ(root.children.size(), 3u);
  EXPECT_TRUE(root.children[0].is("a"));
  EXPECT_TRUE(root.children[1].is_headed("b"));
  EXPECT_EQ(root.children[1].children[1].position.column, 7u);
  EXPECT_EQ(root.children[2].position.line, 2u);
  EXPECT_TRUE(root.children[2].children.empty());
  EXPECT_EQ(root.end.line, 2u);
  EXPECT_EQ(root.end.column, 4u);
}

TEST(Sexpr, MatchesWordsIgnoringCase) {
  const Node root = parse_document("(AND x)", "f");
  EXPECT_TRUE(root.is_headed("and"));
  EXPECT_TRUE(root.children[0].is("and"));
  EXPECT_FALSE(root.children[1].is("and"));
}

TEST(Sexpr, ReportsUnclosedListWhereItOpened) {
  EXPECT_EQ(read_error_of([] { parse_document("(a\n  (b c)\n  (d", "f"); }),
            "f:3:3: unbalanced parentheses: '(' opened here is never closed");
}

TEST(Sexpr, NamesTheSectionThatSwallowedTheNextOne) {
  EXPECT_EQ(
      read_error_of([] { parse_document("(define\n (:action a :effect (p)\n (:action b))", "f"); }),
      "f:2:2: unbalanced parentheses: '(' opened here is not closed before '(:action' at 3:2");
}

TEST(Sexpr, ReportsStrayCloseAndTrailingForms) {
  EXPECT_EQ(read_error_of([] { parse_document("(a b))", "f"); }),
            "f:1:6: unbalanced parentheses: unexpected ')'");
  EXPECT_EQ(read_error_of([] { parse_document("(a b)\n(c)", "f"); }),
            "f:1:5: unbalanced parentheses: this ')' closes the '(' opened at 1:1, but the file "
            "goes on at 2:1 (is there a ')' too many before here?)");
}

TEST(Sexpr, RefusesASecondDefineInOneFile) {
  EXPECT_EQ(read_error_of([] { parse_document("(define (domain d))\n(DEFINE (problem p))", "f"); }),
            "f:2:1: a second '(define' after the one closed at 1:19: a file holds one domain or "
            "one problem");
}

TEST(Lexer, SkipsAByteOrderMark) {
  Lexer lexer("\xEF\xBB\xBF(x", "f");
  const Token open = lexer.next();
  EXPECT_EQ(open.kind, Token::Kind::kOpen);
  EXPECT_EQ(open.position.column, 1u);
}

TEST(Sexpr, RefusesExcessiveNesting) {
  const std::string deep(kMaxNesting + 1, '(');
  EXPECT_EQ(read_error_of([&] { parse_document(deep, "f"); }),
            "f:1:" + std::to_string(kMaxNesting + 1) + ": lists nest deeper than " +
                std::to_string(kMaxNesting) + " levels");
  std::string ok(kMaxNesting, '(');
  ok += std::string(kMaxNesting, ')');
  EXPECT_NO_THROW(parse_document(ok, "f"));
}

TEST(Diagnostic, FormatsWithAndWithoutPosition) {
  EXPECT_EQ((Diagnostic{"a.pddl", 3, 7, "boom"}).str(), "a.pddl:3:7: boom");
  EXPECT_EQ((Diagnostic{"a.pddl", 0, 0, "cannot read file: x"}).str(),
            "a.pddl: cannot read file: x");
  const ReadError error(Diagnostic{"a.pddl", 1, 2, "m"});
  EXPECT_STREQ(error.what(), "a.pddl:1:2: m");
  EXPECT_EQ(error.diagnostic().column, 2u);
}

}  // namespace
}  // namespace ipem::pddl

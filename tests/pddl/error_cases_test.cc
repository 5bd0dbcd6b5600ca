// One test per malformed file in examples/domains/errors, each checking the
// exact message (file:line:col and text).

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>

#include "pddl/reader.h"
#include "test_support.h"

namespace ipem::pddl {
namespace {

struct ErrorCase {
  const char* file;      // in examples/domains/errors
  const char* domain;    // the good domain a problem file is read with; "" for domain files
  const char* expected;  // "line:col: message"
  bool strict = false;   // read with ReadOptions::strict_domain_name (`--strict`)
};

constexpr const char* kBlocks = "blocks/domain.pddl";
constexpr const char* kTransport = "transport/domain.hddl";

const ErrorCase kCases[] = {
    // Files that are not (balanced) PDDL.
    {"unclosed_paren.pddl", "",
     "7:3: unbalanced parentheses: '(' opened here is not closed before '(:action' at 11:3"},
    {"unclosed_at_end.pddl", "", "3:1: unbalanced parentheses: '(' opened here is never closed"},
    {"extra_paren.pddl", "",
     "6:62: unbalanced parentheses: this ')' closes the '(' opened at 3:1, but the file goes on "
     "at 7:3 (is there a ')' too many before here?)"},
    {"extra_paren_at_end.pddl", "", "11:1: unbalanced parentheses: unexpected ')'"},
    {"empty.pddl", "", "1:1: expected '(define', found end of file"},
    {"not_pddl.c", "", "1:1: expected '(define', found '#include'"},
    {"random_text.txt", "", "1:1: expected '(define', found 'Dear'"},
    // Undefined names.
    {"undefined_predicate.pddl", "", "9:19: undefined predicate 'onn'"},
    {"undefined_type.pddl", "", "7:23: undefined type 'blok'"},
    {"undefined_constant.pddl", "", "9:25: undefined constant 'table'"},
    {"undefined_variable.pddl", "", "8:56: undefined variable '?z'"},
    {"undefined_task.hddl", "", "9:12: undefined task 'get-too'"},
    {"undefined_action.hddl", "", "10:16: undefined task or action 'drve'"},
    {"undefined_predicate_init.pddl", kBlocks, "7:6: undefined predicate 'onn'"},
    {"undefined_object.pddl", kBlocks, "7:30: undefined object 'c'"},
    {"undefined_task_htn.hddl", kTransport, "6:28: undefined task or action 'deliverr'"},
    // Arity and types.
    {"wrong_arity_predicate.pddl", "", "8:25: predicate 'on' takes 2 arguments, found 3"},
    {"wrong_arity_task.hddl", "", "10:51: task 'get-to' takes 2 arguments, found 1"},
    {"wrong_arity_action.hddl", "", "10:16: action 'drive' takes 3 arguments, found 2"},
    {"wrong_arity_init.pddl", kBlocks, "6:31: predicate 'clear' takes 1 argument, found 2"},
    {"wrong_type.pddl", "",
     "8:28: variable '?from' of type 'place' does not fit parameter 1 of 'on' (expected "
     "'block')"},
    {"wrong_type_object.hddl", kTransport,
     "8:20: object 'truck1' of type 'truck' does not fit parameter 2 of 'at' (expected "
     "'location')"},
    // Duplicate definitions.
    {"duplicate_predicate.pddl", "", "6:17: duplicate predicate 'clear' (first defined at 5:17)"},
    {"duplicate_constant.pddl", "", "4:38: duplicate constant 'table' (first defined at 4:15)"},
    {"duplicate_action.pddl", "", "10:12: duplicate action 'move' (first defined at 6:12)"},
    {"duplicate_parameter.pddl", "", "7:43: duplicate parameter '?b'"},
    {"duplicate_task.hddl", "", "7:10: duplicate task 'get-to' (first defined at 6:10)"},
    {"duplicate_method.hddl", "", "11:12: duplicate method 'm-drive' (first defined at 7:12)"},
    {"duplicate_task_id.hddl", "", "10:49: duplicate task id 'leg' (first used at 10:21)"},
    {"duplicate_object.pddl", kBlocks, "6:13: duplicate object 'a' (first defined at 5:13)"},
    // Structure.
    {"missing_parameters.pddl", "", "7:5: expected ':parameters', found ':precondition'"},
    {"wrong_domain.pddl", kBlocks,
     "4:12: problem is for domain 'logistics', but the domain is 'blocks' (refused under "
     "--strict)",
     true},
    {"lone_question_mark.pddl", "", "7:25: expected a variable name after '?'"},
    {"unknown_task_id.hddl", "", "11:42: undefined task id 'leg3'"},
    {"unknown_task_id_htn.hddl", kTransport, "8:33: undefined task id 'back'"},
    {"cyclic_ordering.hddl", "", "11:20: cyclic ordering: leg1 < leg2 < leg3 < leg1"},
    {"cyclic_ordering_htn.hddl", kTransport, "8:24: cyclic ordering: there < home < there"},
    {"cyclic_types.pddl", "", "4:11: cyclic type hierarchy: place - block - place"},
    {"cyclic_supertypes.pddl", "", "6:11: cyclic type hierarchy: vehicle - van - vehicle"},
    // The Ivar extension.
    {"ivar_not_parameter.pddl", "", "9:13: ivar '?dish' is not a parameter of action 'ask'"},
    {"ivar_duplicate.pddl", "", "9:20: duplicate ivar '?thing'"},
    {"ivar_equals_constant.pddl", "",
     "10:37: ivar '?thing' of action 'ask' may not be equated with the constant 'fondue'"},
    // Outside the supported language.
    {"unsupported_requirement.pddl", "", "3:26: unsupported requirement :durative-actions"},
    {"unsupported_or.pddl", "", "8:39: unsupported construct 'or' (disjunction)"},
    {"unsupported_imply.pddl", "", "8:39: unsupported construct 'imply' (implication)"},
    {"unsupported_forall.pddl", "",
     "8:20: unsupported construct 'forall' (universal quantification)"},
    {"unsupported_exists.pddl", "",
     "8:36: unsupported construct 'exists' (existential quantification)"},
    {"unsupported_when.pddl", "", "9:31: unsupported construct 'when' (conditional effect)"},
    {"unsupported_increase.pddl", "", "9:51: unsupported construct 'increase' (numeric effect)"},
    {"unsupported_numeric_comparison.pddl", "",
     "8:39: unsupported construct '>' (numeric comparison)"},
    {"unsupported_functions.pddl", "", "5:4: unsupported section ':functions' (numeric fluents)"},
    {"unsupported_derived.pddl", "", "6:4: unsupported section ':derived' (derived predicates)"},
    {"unsupported_durative_action.pddl", "",
     "6:4: unsupported section ':durative-action' (durative actions)"},
    {"unknown_section.pddl", "", "6:4: unsupported section ':axioms'"},
    {"unsupported_metric.pddl", kBlocks, "8:4: unsupported section ':metric' (plan metrics)"},
};

class ErrorFile : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ErrorFile, FailsWithTheExactMessage) {
  const ErrorCase& c = GetParam();
  const std::string file = testing::example(std::string("errors/") + c.file);
  ReadOptions options;
  options.strict_domain_name = c.strict;
  const std::string actual = testing::read_error_of([&] {
    if (std::string(c.domain).empty()) {
      read_domain_file(file, options);
    } else {
      read_files(testing::example(c.domain), file, options);
    }
  });
  EXPECT_EQ(actual, file + ":" + c.expected);
}

std::string case_name(const ::testing::TestParamInfo<ErrorCase>& info) {
  std::string name = info.param.file;
  std::replace_if(
      name.begin(), name.end(), [](char ch) { return !std::isalnum(ch); }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Examples, ErrorFile, ::testing::ValuesIn(kCases), case_name);

TEST(ErrorFiles, EveryFileInTheFolderHasACase) {
  std::set<std::string> on_disk;
  for (const auto& entry : std::filesystem::directory_iterator(testing::examples_dir() / "errors"))
    on_disk.insert(entry.path().filename().string());
  std::set<std::string> covered;
  for (const ErrorCase& c : kCases) covered.insert(c.file);
  EXPECT_EQ(on_disk, covered);
}

}  // namespace
}  // namespace ipem::pddl

#include "pddl/reader.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <utility>

#include "pddl/domain_reader.h"
#include "pddl/lexer.h"
#include "pddl/problem_reader.h"
#include "pddl/sexpr.h"
#include "pddl/syntax.h"

namespace ipem::pddl {
namespace {

// Looks at the first two tokens before parsing the whole text, so that an
// empty file or one that is not PDDL at all (C code, prose) gets "expected
// '(define'" rather than a complaint about its parentheses.
void expect_define(const Source& source, std::string_view text) {
  Lexer lexer(text, source.file());
  const Token open = lexer.next();
  if (open.kind == Token::Kind::kEnd)
    source.fail(open.position, "expected '(define', found end of file");
  if (open.kind != Token::Kind::kOpen)
    source.fail(open.position, "expected '(define', found " + quote(open.text));
  const Token word = lexer.next();
  if (word.kind == Token::Kind::kEnd)
    source.fail(word.position, "expected 'define', found end of file");
  if (word.kind != Token::Kind::kAtom || blackboard::SymbolTable::fold(word.text) != "define")
    source.fail(word.position, "expected 'define', found " + quote(word.text));
}

Node parse(const Source& source, std::string_view text) {
  expect_define(source, text);
  return parse_document(text, source.file());
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

std::string read_text_file(const std::filesystem::path& path) {
  auto fail = [&](int error) -> std::string {
    throw ReadError(
        {path.string(), 0, 0, std::string("cannot read file: ") + std::strerror(error)});
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return fail(EISDIR);
  errno = 0;
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) return fail(errno != 0 ? errno : ENOENT);
  std::string text;
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) text.append(buffer, n);
  if (std::ferror(file.get())) return fail(errno != 0 ? errno : EIO);
  return text;
}

blackboard::Domain read_domain(std::string_view text, std::string file_name,
                               const ReadOptions& options) {
  const Source source(std::move(file_name));
  const Node root = parse(source, text);
  return read_domain_form(source, root, options.warnings);
}

blackboard::Domain read_domain_file(const std::filesystem::path& path, const ReadOptions& options) {
  return read_domain(read_text_file(path), path.string(), options);
}

blackboard::Problem read_problem(blackboard::Domain& domain, std::string_view text,
                                 std::string file_name, const ReadOptions& options) {
  const Source source(std::move(file_name));
  const Node root = parse(source, text);
  return read_problem_form(source, domain, root, options);
}

blackboard::Problem read_problem_file(blackboard::Domain& domain, const std::filesystem::path& path,
                                      const ReadOptions& options) {
  return read_problem(domain, read_text_file(path), path.string(), options);
}

blackboard::PlanningTask read_strings(std::string_view domain_text, std::string_view problem_text,
                                      std::string domain_name, std::string problem_name,
                                      const ReadOptions& options) {
  blackboard::PlanningTask task;
  task.domain = read_domain(domain_text, std::move(domain_name), options);
  task.problem = read_problem(task.domain, problem_text, std::move(problem_name), options);
  return task;
}

blackboard::PlanningTask read_files(const std::filesystem::path& domain,
                                    const std::filesystem::path& problem,
                                    const ReadOptions& options) {
  blackboard::PlanningTask task;
  task.domain = read_domain_file(domain, options);
  task.problem = read_problem_file(task.domain, problem, options);
  return task;
}

}  // namespace ipem::pddl

#pragma once
// Interned names. PDDL and HDDL names are case-insensitive, so a symbol
// stands for a name folded to lower case and every later comparison is an
// integer compare. Output keeps the spelling, though: the IPC 2020 HTN
// verifier compares names as written, so a name prints as its declaration
// wrote it (docs/language.md).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace ipem::blackboard {

using Symbol = std::uint32_t;

// Owns the spellings of every name in one domain/problem pair. Symbols are
// dense indices, so tables keyed by symbol can be plain vectors.
class SymbolTable {
 public:
  // The symbol for `name`, compared case-insensitively, created if new. A
  // new symbol takes `name`'s spelling until a declaration gives it one.
  Symbol intern(std::string_view name);
  // The same, where `name` is declared (a type, constant, object, predicate,
  // action, task or method): the first declaration's spelling is the one
  // name() returns from then on, whatever uses came before it (a variable
  // `?a` does not respell the object `A`).
  Symbol declare(std::string_view name);
  // The symbol for `name` if it was interned before.
  std::optional<Symbol> find(std::string_view name) const;
  // The spelling: as first declared, else as first written.
  const std::string& name(Symbol symbol) const { return names_[symbol]; }
  // The lower-case form every lookup compares.
  const std::string& key(Symbol symbol) const { return keys_[symbol]; }
  std::size_t size() const { return names_.size(); }

  static std::string fold(std::string_view name);

 private:
  std::vector<std::string> names_;
  std::vector<std::string> keys_;
  std::vector<bool> declared_;
  std::unordered_map<std::string, Symbol> index_;
};

}  // namespace ipem::blackboard

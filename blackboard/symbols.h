#pragma once
// Interned names. PDDL and HDDL names are case-insensitive, so a symbol is
// interned in lower case; every later comparison is an integer compare.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace ipem::blackboard {

using Symbol = std::uint32_t;

// Owns the spelling of every name in one domain/problem pair. Symbols are
// dense indices, so tables keyed by symbol can be plain vectors.
class SymbolTable {
 public:
  // Returns the symbol for `name` (folded to lower case), creating it if new.
  Symbol intern(std::string_view name);
  // The symbol for `name` if it was interned before.
  std::optional<Symbol> find(std::string_view name) const;
  const std::string& name(Symbol symbol) const { return names_[symbol]; }
  std::size_t size() const { return names_.size(); }

  static std::string fold(std::string_view name);

 private:
  std::vector<std::string> names_;
  std::unordered_map<std::string, Symbol> index_;
};

}  // namespace ipem::blackboard

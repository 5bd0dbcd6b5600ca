#include "blackboard/symbols.h"

#include <cctype>

namespace ipem::blackboard {

std::string SymbolTable::fold(std::string_view name) {
  std::string folded(name);
  for (char& c : folded) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return folded;
}

Symbol SymbolTable::intern(std::string_view name) {
  std::string folded = fold(name);
  auto it = index_.find(folded);
  if (it != index_.end()) return it->second;
  const auto symbol = static_cast<Symbol>(names_.size());
  names_.emplace_back(name);
  keys_.push_back(folded);
  declared_.push_back(false);
  index_.emplace(std::move(folded), symbol);
  return symbol;
}

Symbol SymbolTable::declare(std::string_view name) {
  const Symbol symbol = intern(name);
  if (!declared_[symbol]) {
    names_[symbol] = std::string(name);
    declared_[symbol] = true;
  }
  return symbol;
}

std::optional<Symbol> SymbolTable::find(std::string_view name) const {
  auto it = index_.find(fold(name));
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

}  // namespace ipem::blackboard

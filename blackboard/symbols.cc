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
  names_.push_back(folded);
  index_.emplace(std::move(folded), symbol);
  return symbol;
}

std::optional<Symbol> SymbolTable::find(std::string_view name) const {
  auto it = index_.find(fold(name));
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

}  // namespace ipem::blackboard

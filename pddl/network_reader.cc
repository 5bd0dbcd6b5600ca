#include "pddl/network_reader.h"

#include <optional>
#include <set>
#include <unordered_map>
#include <utility>

#include "pddl/graph_cycle.h"

namespace ipem::pddl {

using blackboard::Subtask;
using blackboard::Symbol;
using blackboard::TaskNetwork;

namespace {

// `()`, one item, or `(and item...)`: the three shapes HDDL allows for the
// subtask, ordering and constraint lists.
std::vector<const Node*> items_of(const Source& source, const Node& value, std::string_view what) {
  if (value.is_atom())
    source.fail(value, "expected " + std::string(what) + ", found " + describe(value));
  std::vector<const Node*> items;
  if (value.children.empty()) return items;
  if (value.is_headed("and")) {
    for (std::size_t i = 1; i < value.children.size(); ++i) items.push_back(&value.children[i]);
    return items;
  }
  items.push_back(&value);
  return items;
}

struct Edge {
  std::uint32_t before = 0;
  std::uint32_t after = 0;
  const Node* written = nullptr;  // the `(< a b)` it came from; null when implied by order
};

bool earlier(const Node* a, const Node* b) {
  return a->position.line != b->position.line ? a->position.line < b->position.line
                                              : a->position.column < b->position.column;
}

}  // namespace

TaskNetwork read_network(const BodyReader& reader, blackboard::SymbolTable& symbols,
                         const NetworkSyntax& syntax) {
  const Source& source = reader.source();
  TaskNetwork network;
  std::unordered_map<Symbol, std::uint32_t> by_id;
  std::unordered_map<Symbol, Position> id_position;
  std::vector<bool> named;

  if (syntax.subtasks) {
    for (const Node* item : items_of(source, *syntax.subtasks.value, "a list of subtasks")) {
      if (item->is_atom() || item->children.empty())
        source.fail(*item, "expected a subtask, found " + describe(*item));
      const Node* call = item;
      std::optional<Symbol> id;
      if (item->children.size() == 2 && item->children[1].is_list()) {
        const Node& id_node = item->children[0];
        expect_name(source, id_node, "a task id");
        id = symbols.intern(id_node.text);
        if (auto seen = id_position.find(*id); seen != id_position.end())
          source.fail(id_node, "duplicate task id " + describe(id_node) + " (first used at " +
                                   at(seen->second) + ")");
        id_position.emplace(*id, id_node.position);
        call = &item->children[1];
      }
      const auto index = static_cast<std::uint32_t>(network.subtasks.size());
      if (id) by_id.emplace(*id, index);
      network.subtasks.push_back(Subtask{id.value_or(0), reader.task_call(*call, true)});
      named.push_back(id.has_value());
    }
  }
  // Generated ids are `_<position>`, lengthened by '_' until no id written
  // in this network has that spelling.
  for (std::size_t i = 0; i < network.subtasks.size(); ++i) {
    if (named[i]) continue;
    std::string candidate = "_" + std::to_string(i + 1);
    while (true) {
      const auto existing = symbols.find(candidate);
      if (!existing || !id_position.count(*existing)) break;
      candidate.insert(candidate.begin(), '_');
    }
    network.subtasks[i].id = symbols.intern(candidate);
  }

  std::vector<Edge> edges;
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;  // each pair kept once
  auto add_edge = [&](std::uint32_t before, std::uint32_t after, const Node* written) {
    if (seen.emplace(before, after).second) edges.push_back({before, after, written});
  };
  if (syntax.ordered)
    for (std::uint32_t i = 0; i + 1 < network.subtasks.size(); ++i) add_edge(i, i + 1, nullptr);

  if (syntax.ordering) {
    for (const Node* item : items_of(source, *syntax.ordering.value, "a list of orderings")) {
      const auto& c = item->children;
      const Node* first = nullptr;
      const Node* second = nullptr;
      if (item->is_list() && c.size() == 3 && c[0].is("<")) {
        first = &c[1];
        second = &c[2];
      } else if (item->is_list() && c.size() == 3 && c[1].is("<")) {
        first = &c[0];
        second = &c[2];
      } else {
        source.fail(*item, "expected '(< ID ID)', found " + describe(*item));
      }
      auto resolve = [&](const Node& id) -> std::uint32_t {
        expect_name(source, id, "a task id");
        if (const auto symbol = symbols.find(id.text))
          if (auto it = by_id.find(*symbol); it != by_id.end()) return it->second;
        source.fail(id, "undefined task id " + describe(id));
      };
      const std::uint32_t before = resolve(*first);
      add_edge(before, resolve(*second), item);
    }
  }

  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const Edge& e : edges) pairs.emplace_back(e.before, e.after);
  if (auto cycle = find_cycle(network.subtasks.size(), pairs)) {
    std::string text;
    const Node* report = nullptr;
    for (std::size_t index : *cycle) {
      const Edge& e = edges[index];
      text += symbols.name(network.subtasks[e.before].id) + " < ";
      if (e.written && (!report || earlier(e.written, report))) report = e.written;
    }
    text += symbols.name(network.subtasks[edges[cycle->front()].before].id);
    source.fail(report ? *report : *syntax.ordering.keyword, "cyclic ordering: " + text);
  }
  for (const Edge& e : edges) network.orderings.emplace_back(e.before, e.after);

  if (syntax.constraints) network.constraints = reader.constraints(*syntax.constraints.value);
  return network;
}

}  // namespace ipem::pddl

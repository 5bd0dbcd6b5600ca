// The schema sections of a domain: `:task` declarations, `:action` (with
// the Ivar extension) and `:method`. Declared in domain_reader.h.

#include <algorithm>
#include <utility>

#include "pddl/body_reader.h"
#include "pddl/domain_reader.h"
#include "pddl/network_reader.h"

namespace ipem::pddl {

using blackboard::ActionSchema;
using blackboard::CompoundTask;
using blackboard::Method;
using blackboard::Symbol;

namespace {

// Checks a schema name and returns its symbol. `table` holds the names of
// its own kind (duplicates are refused); actions and compound tasks also
// share one namespace, since a subtask names either.
Symbol read_schema_name(DomainContext& c, const Node& form, std::string_view kind) {
  if (form.children.size() < 2)
    c.source.fail(form.end, "expected " + std::string(kind) + " name, found ')'");
  const Node& name = form.children[1];
  expect_name(c.source, name, std::string(kind) + " name");
  if (is_reserved_word(name))
    c.source.fail(name, describe(name) + " is a reserved word and cannot be a name");
  return c.domain.symbols.declare(name.text);
}

Scope schema_scope(const DomainContext& c, const std::vector<blackboard::Parameter>& parameters) {
  return Scope{&parameters, &c.domain.constants, &c.index.constants, "constant", ""};
}

}  // namespace

void read_task_declaration(DomainContext& c, const Node& form) {
  const Symbol symbol = read_schema_name(c, form, "a task");
  const Node& name = form.children[1];
  if (auto it = c.index.tasks.find(symbol); it != c.index.tasks.end())
    c.source.fail(name, "duplicate task " + describe(name) + " (first defined at " +
                            at(c.domain.tasks[it->second].location) + ")");
  static const KeywordSpec kSpecs[] = {{{":parameters"}, false}};
  const auto values = read_keywords(c.source, form, 2, kSpecs, ":task");
  CompoundTask task;
  task.name = symbol;
  task.location = c.source.location(name);
  task.spelling = name.text;
  if (values[0]) task.parameters = read_parameters(c.source, c.domain, c.index, *values[0].value);
  c.index.tasks.emplace(symbol, static_cast<std::uint32_t>(c.domain.tasks.size()));
  c.domain.tasks.push_back(std::move(task));
}

void read_action(DomainContext& c, const Node& form) {
  const Symbol symbol = read_schema_name(c, form, "an action");
  const Node& name = form.children[1];
  if (auto it = c.index.actions.find(symbol); it != c.index.actions.end())
    c.source.fail(name, "duplicate action " + describe(name) + " (first defined at " +
                            at(c.domain.actions[it->second].location) + ")");
  if (auto it = c.index.tasks.find(symbol); it != c.index.tasks.end())
    c.source.fail(name, "action " + describe(name) + " has the name of the task defined at " +
                            at(c.domain.tasks[it->second].location));
  static const KeywordSpec kSpecs[] = {{{":parameters"}, true},
                                       {{":ivars"}, false},
                                       {{":precondition"}, false},
                                       {{":effect"}, false}};
  const auto values = read_keywords(c.source, form, 2, kSpecs, ":action");

  ActionSchema action;
  action.name = symbol;
  action.location = c.source.location(name);
  action.spelling = name.text;
  action.parameters = read_parameters(c.source, c.domain, c.index, *values[0].value);

  if (values[1]) {
    const Node& list = *values[1].value;
    expect_list(c.source, list, "a list of variables after ':ivars'");
    for (const Node& variable : list.children) {
      if (!is_variable(variable))
        c.source.fail(variable, "expected a variable, found " + describe(variable));
      const auto var = c.domain.symbols.find(variable_name(variable));
      std::uint32_t index = 0;
      while (index < action.parameters.size() && (!var || action.parameters[index].name != *var))
        ++index;
      if (index == action.parameters.size())
        c.source.fail(variable, "ivar " + describe(variable) + " is not a parameter of action " +
                                    describe(name));
      if (std::find(action.ivars.begin(), action.ivars.end(), index) != action.ivars.end())
        c.source.fail(variable, "duplicate ivar " + describe(variable));
      action.ivars.push_back(index);
    }
    std::sort(action.ivars.begin(), action.ivars.end());
  }

  const BodyReader body(c.source, c.domain, c.index, schema_scope(c, action.parameters));
  const std::string action_name = action.spelling;
  if (values[2])
    action.precondition = body.condition(*values[2].value, {&action.ivars, action_name});
  if (values[3]) action.effects = body.effects(*values[3].value);
  c.index.actions.emplace(symbol, static_cast<std::uint32_t>(c.domain.actions.size()));
  c.domain.actions.push_back(std::move(action));
}

void read_method(DomainContext& c, const Node& form) {
  const Symbol symbol = read_schema_name(c, form, "a method");
  const Node& name = form.children[1];
  if (auto it = c.index.methods.find(symbol); it != c.index.methods.end())
    c.source.fail(name, "duplicate method " + describe(name) + " (first defined at " +
                            at(c.domain.methods[it->second].location) + ")");
  static const KeywordSpec kSpecs[] = {
      {{":parameters"}, true},
      {{":task"}, true},
      {{":precondition"}, false},
      {{":subtasks", ":tasks", ":ordered-subtasks", ":ordered-tasks"}, false},
      {{":ordering", ":order"}, false},
      {{":constraints"}, false}};
  const auto values = read_keywords(c.source, form, 2, kSpecs, ":method");

  Method method;
  method.name = symbol;
  method.location = c.source.location(name);
  method.spelling = name.text;
  method.parameters = read_parameters(c.source, c.domain, c.index, *values[0].value);
  const BodyReader body(c.source, c.domain, c.index, schema_scope(c, method.parameters));
  method.task = body.task_call(*values[1].value, false);
  if (values[2]) method.precondition = body.condition(*values[2].value);
  NetworkSyntax network{values[3], false, values[4], values[5]};
  network.ordered = values[3] && (values[3].keyword->is(":ordered-subtasks") ||
                                  values[3].keyword->is(":ordered-tasks"));
  method.network = read_network(body, c.domain.symbols, network);

  const auto id = static_cast<std::uint32_t>(c.domain.methods.size());
  c.domain.tasks[method.task.index].methods.push_back(id);
  c.index.methods.emplace(symbol, id);
  c.domain.methods.push_back(std::move(method));
}

}  // namespace ipem::pddl

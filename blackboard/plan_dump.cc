// Plan::dump(): one canonical text of the whole plan state. Everything is
// listed in id or sorted order so that equal states give equal text; tests
// compare it before an operation and after its undo.
#include <algorithm>
#include <map>
#include <sstream>

#include "blackboard/plan.h"
#include "blackboard/plan_names.h"

namespace ipem::blackboard {
namespace {

std::string range_list(const std::vector<RangeId>& ranges) {
  std::string text;
  for (RangeId r : ranges) text += " r" + std::to_string(r);
  return text;
}

}  // namespace

std::string Plan::step_name(StepId step) const { return PlanNamer(*this).step(step); }

std::string Plan::dump() const {
  const PlanNamer names(*this);
  std::ostringstream out;

  out << "steps\n";
  for (StepId s = 0; s < steps_.size(); ++s) {
    const StepRecord& step = steps_[s];
    out << "  " << names.labelled_step(s) << " " << to_string(step.kind) << " "
        << to_string(step.state);
    if (step.expanded) {
      out << " expanded by " << domain().name_of(domain().methods[step.method]) << " into";
      for (StepId child : step.children) out << " s" << child;
    } else if (!step.alive) {
      out << " removed";
    }
    if (step.parent != kNoStep) out << " child of s" << step.parent;
    // The lists in their own order: knowledge sources iterate them.
    if (!step.produced.empty()) out << " produces" << range_list(step.produced);
    if (!step.consumed.empty()) out << " consumes" << range_list(step.consumed);
    out << "\n";
  }

  out << "orders\n";
  std::vector<std::pair<StepId, StepId>> edges = order_.edges();
  std::sort(edges.begin(), edges.end());
  for (const auto& [before, after] : edges) out << "  s" << before << " < s" << after << "\n";

  // Classes that hold a variable, by name; members ascending by node.
  out << "classes\n";
  std::map<VarId, std::vector<VarId>> classes;  // representative -> members
  for (VarId v = static_cast<VarId>(bindings_.object_count()); v < bindings_.node_count(); ++v)
    classes[bindings_.find(v)];
  for (VarId v = 0; v < bindings_.node_count(); ++v) {
    const auto it = classes.find(bindings_.find(v));
    if (it != classes.end()) it->second.push_back(v);
  }
  // Bound classes first by object, then free ones by smallest variable.
  std::map<std::pair<bool, VarId>, std::string> class_lines;
  for (const auto& [representative, members] : classes) {
    std::string line = names.node(representative) + ":";
    bool ivar = false;
    for (VarId member : members) {
      line += " " + names.raw_node(member);
      ivar = ivar || bindings_.is_ivar(member);
    }
    if (ivar) line += " ivar";
    line += " | domain";
    for (ObjectId object : bindings_.domain(representative)) line += " " + names.object(object);
    const std::optional<ObjectId> value = bindings_.value(representative);
    const VarId smallest_variable = *std::find_if(
        members.begin(), members.end(), [&](VarId m) { return m >= bindings_.object_count(); });
    class_lines.emplace(std::pair{!value.has_value(), value ? *value : smallest_variable}, line);
  }
  for (const auto& [key, line] : class_lines) out << "  " << line << "\n";

  out << "constraints\n";
  for (const Constraint& constraint : constraints_) {
    if (!constraint.live) continue;
    out << "  " << names.raw_node(constraint.lhs) << (constraint.equal ? " = " : " != ")
        << names.raw_node(constraint.rhs) << " by " << PlanNamer::owner(constraint.owner) << "\n";
  }

  out << "ranges\n";
  for (const RangeRecord& record : ranges_) {
    const Range& r = record.range;
    out << "  r" << r.id << " s" << r.producer;
    if (closed_world(r.id)) {
      out << " closed-world";
    } else {
      out << (r.producer == kBeginStep ? " fact f" : " eff ") << r.effect;
    }
    out << " -> s" << r.consumer << " pre " << r.precondition;
    if (record.alive) {
      out << " " << names.literal(produced_literal(r.id));
      if (range_unsupported(r.id)) out << " unsupported";
      if (record.news_after != record.made_at) out << " kept until @" << record.news_after;
    } else {
      out << " removed";
    }
    out << "\n";
  }

  out << "cwd\n";
  for (CwdFactId f = 0; f < cwd_.size(); ++f)
    out << "  f" << f << " " << names.atom(cwd_[f].atom) << (cwd_[f].alive ? "" : " removed")
        << (cwd_[f].ranges.empty() ? "" : " supports" + range_list(cwd_[f].ranges)) << "\n";

  out << "network\n  variables";
  for (VarId v : network_variables_) out << " " << names.raw_node(v);
  out << "\n  steps";
  for (StepId s : network_steps_) out << " s" << s;
  out << "\n";
  return out.str();
}

}  // namespace ipem::blackboard

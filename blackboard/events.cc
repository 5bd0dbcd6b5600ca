#include "blackboard/events.h"

#include <sstream>

#include <array>
#include <cctype>

namespace ipem::blackboard {
namespace {

constexpr std::array<EventKind, kEventKindCount> kKinds = {
    EventKind::kStepAdded,         EventKind::kStepRemoved,    EventKind::kOrderAdded,
    EventKind::kOrderRemoved,      EventKind::kBindingAdded,   EventKind::kSeparationAdded,
    EventKind::kBindingsWithdrawn, EventKind::kRangeAdded,     EventKind::kRangeRemoved,
    EventKind::kCwdFactAdded,      EventKind::kCwdFactRemoved, EventKind::kStepStateChanged,
    EventKind::kStepExpanded,      EventKind::kVariableAdded,  EventKind::kIvarSettled,
    EventKind::kRangeKept,
};

constexpr std::array<std::string_view, kEventKindCount> kNames = {
    "StepAdded",    "StepRemoved",     "OrderAdded",        "OrderRemoved",
    "BindingAdded", "SeparationAdded", "BindingsWithdrawn", "RangeAdded",
    "RangeRemoved", "CwdFactAdded",    "CwdFactRemoved",    "StepStateChanged",
    "StepExpanded", "VariableAdded",   "IvarSettled",       "RangeKept",
};

bool equal_folded(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
    text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    text.remove_suffix(1);
  return text;
}

std::string step_text(StepId step) {
  if (step == kNoStep) return "none";
  std::string text = "s";
  text += std::to_string(step);
  return text;
}

}  // namespace

std::span<const EventKind> all_event_kinds() { return kKinds; }

std::string_view to_string(EventKind kind) {
  const auto index = static_cast<std::size_t>(kind);
  return index < kNames.size() ? kNames[index] : std::string_view("?");
}

std::optional<EventKind> parse_event_kind(std::string_view name) {
  name = trim(name);
  for (std::size_t i = 0; i < kNames.size(); ++i)
    if (equal_folded(name, kNames[i])) return kKinds[i];
  return std::nullopt;
}

std::optional<EventMask> parse_event_mask(std::string_view names) {
  EventMask mask = kNoEvents;
  while (true) {
    const std::size_t cut = names.find_first_of(",|");
    const std::string_view item = trim(names.substr(0, cut));
    if (equal_folded(item, "all")) {
      mask |= kAllEvents;
    } else if (!equal_folded(item, "none")) {
      const std::optional<EventKind> kind = parse_event_kind(item);
      if (!kind) return std::nullopt;
      mask |= event_mask(*kind);
    }
    if (cut == std::string_view::npos) break;
    names.remove_prefix(cut + 1);
  }
  return mask;
}

std::string describe_event_mask(EventMask mask) {
  std::string text;
  for (EventKind kind : kKinds) {
    if (!mask_contains(mask, kind)) continue;
    if (!text.empty()) text += ",";
    text += to_string(kind);
  }
  return text;
}

std::string describe_event(const Event& event) {
  // A stream rather than operator+ chains: GCC 12 at -O3 reports a false
  // -Wrestrict on `"literal" + std::string` (GCC bug 105329).
  std::ostringstream text;
  text << to_string(event.kind);
  switch (event.kind) {
    case EventKind::kStepAdded:
    case EventKind::kStepRemoved:
      text << ' ' << step_text(event.step);
      break;
    case EventKind::kOrderAdded:
    case EventKind::kOrderRemoved:
      text << ' ' << step_text(event.step) << " < " << step_text(event.other_step);
      break;
    case EventKind::kBindingAdded:
    case EventKind::kSeparationAdded:
      text << ' ' << event.lhs << (event.kind == EventKind::kBindingAdded ? " = " : " != ")
           << event.rhs << " owner " << event.owner;
      break;
    case EventKind::kBindingsWithdrawn:
      text << " owner " << event.owner;
      break;
    case EventKind::kRangeAdded:
    case EventKind::kRangeRemoved:
    case EventKind::kRangeKept:
      text << " r" << event.range;
      break;
    case EventKind::kCwdFactAdded:
    case EventKind::kCwdFactRemoved:
      text << " f" << event.fact;
      break;
    case EventKind::kStepStateChanged:
      text << ' ' << step_text(event.step) << ' ' << to_string(event.old_state) << " -> "
           << to_string(event.new_state);
      break;
    case EventKind::kStepExpanded:
      text << ' ' << step_text(event.step) << " method " << event.method;
      break;
    case EventKind::kVariableAdded:
    case EventKind::kIvarSettled:
      text << " node " << event.lhs;
      break;
  }
  return text.str();
}

}  // namespace ipem::blackboard

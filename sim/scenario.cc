#include "sim/scenario.h"

#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pddl/diagnostic.h"
#include "pddl/lexer.h"
#include "pddl/reader.h"
#include "pddl/sexpr.h"
#include "sim/scenario_syntax.h"

namespace ipem::sim {

namespace bb = ipem::blackboard;
using namespace scenario_syntax;

namespace {

// A generous bound that still stops a typo (1000000) from allocating a
// simulator with a million effectors.
constexpr std::uint64_t kMaxEffectors = 1024;

struct SectionSpec {
  std::string_view keyword;
  bool repeatable = false;
};

constexpr std::array<SectionSpec, 10> kSections = {{
    {":domain", false},
    {":problem", false},
    {":effectors", false},
    {":seed", false},
    {":horizon", false},
    {":cycle-time", false},
    {":action", true},
    {":event", true},
    {":failure", true},
    {":random-events", false},
}};

std::string section_list() {
  std::vector<std::string> names;
  for (const SectionSpec& spec : kSections) names.push_back(std::string(spec.keyword));
  return join_names(names, names.size());
}

// Looks at the first tokens before parsing the whole text, so an empty file
// or one that is not s-expressions at all gets "expected '(define'" rather
// than a complaint about its parentheses (as the PDDL reader does).
void expect_define(const Source& source, std::string_view text) {
  pddl::Lexer lexer(text, source.file());
  const pddl::Token open = lexer.next();
  if (open.kind != pddl::Token::Kind::kOpen) {
    source.fail(open.position,
                "expected '(define (scenario NAME) ...)', found " +
                    (open.kind == pddl::Token::Kind::kEnd ? std::string("end of file")
                                                          : "'" + std::string(open.text) + "'"));
  }
  const pddl::Token word = lexer.next();
  if (word.kind != pddl::Token::Kind::kAtom || bb::SymbolTable::fold(word.text) != "define") {
    source.fail(word.position,
                "expected 'define', found " + (word.kind == pddl::Token::Kind::kEnd
                                                   ? std::string("end of file")
                                                   : "'" + std::string(word.text) + "'"));
  }
}

// The name in `(scenario NAME)`; a PDDL file gets a hint of what it is.
std::string read_header(const Source& source, const pddl::Node& root) {
  if (root.children.size() < 2) {
    source.fail(root.end, "expected '(scenario NAME)' after 'define', found ')'");
  }
  const pddl::Node& header = root.children[1];
  for (const char* pddl_kind : {"domain", "problem"}) {
    if (header.is_headed(pddl_kind)) {
      source.fail(header, "expected '(scenario NAME)', found " + describe(header) +
                              ": this is a PDDL " + pddl_kind +
                              ", not a scenario; a scenario names its " + pddl_kind +
                              " file in a (:" + pddl_kind + " \"FILE\") section");
    }
  }
  if (!header.is_headed("scenario")) {
    source.fail(header, "expected '(scenario NAME)', found " + describe(header));
  }
  if (header.children.size() != 2 || !is_name(header.children[1])) {
    source.fail(header, "expected one name in '(scenario NAME)', found " +
                            std::to_string(header.children.size() - 1) + " items");
  }
  return header.children[1].text;
}

const pddl::Node& single_value(const Source& source, const pddl::Node& section) {
  if (section.children.size() != 2) {
    source.fail(section, "(" + section.children.front().text + " ...) takes one value, found " +
                             std::to_string(section.children.size() - 1));
  }
  return section.children[1];
}

// `"../domains/blocks/domain.pddl"` or unquoted; relative to `base`.
std::filesystem::path read_path(const Source& source, const pddl::Node& section,
                                const std::filesystem::path& base) {
  // The lexer splits at spaces, so `"my file.pddl"` arrives as two atoms:
  // say so before complaining about the number of values.
  const pddl::Node* first = section.children.size() > 1 ? &section.children[1] : nullptr;
  const std::string text = first && first->is_atom() ? first->text : std::string();
  const bool opens = !text.empty() && text.front() == '"';
  const bool closes = text.size() >= 2 && text.back() == '"';
  if (first && (!first->is_atom() || opens != closes || text == "\"\"")) {
    source.fail(*first, "expected a file name such as \"../domains/blocks/domain.pddl\", found " +
                            describe(*first) +
                            " (a file name cannot contain spaces, parentheses or ';')");
  }
  single_value(source, section);
  std::filesystem::path path(opens ? text.substr(1, text.size() - 2) : text);
  return (path.is_absolute() ? path : base / path).lexically_normal();
}

// The text of the domain or problem file; a file that cannot be read is
// reported at the section naming it, so the user knows which file it was.
std::string read_named_file(const Source& source, const pddl::Node& section,
                            const std::filesystem::path& path, std::string_view what) {
  try {
    return pddl::read_text_file(path);
  } catch (const pddl::ReadError& error) {
    std::string reason = error.diagnostic().message;
    const std::string prefix = "cannot read file: ";
    if (reason.starts_with(prefix)) reason = reason.substr(prefix.size());
    source.fail(section.children[1], "cannot read the " + std::string(what) + " file '" +
                                         path.string() + "': " + reason);
  }
}

// Reads the sections that need the task, checking each where it is written.
class SettingsReader {
 public:
  SettingsReader(const Source& source, const bb::PlanningTask& task, SimulationSettings& settings)
      : source_(source), task_(task), settings_(settings) {}

  void read_action(const pddl::Node& section);
  void read_event(const pddl::Node& section);
  void read_failure(const pddl::Node& section);
  void read_random_events(const pddl::Node& section);
  // Checks that need every section read: delays against durations, which
  // (:action) may give after (:failure).
  void check_delays() const;

 private:
  struct Delay {
    bb::ActionId action = 0;
    const pddl::Node* value = nullptr;
    Time delay = 0;
    std::string what;  // "the delay of (clear ?from)"
  };
  Time duration(bb::ActionId action) const;

  const Source& source_;
  const bb::PlanningTask& task_;
  SimulationSettings& settings_;
  std::map<bb::ActionId, pddl::Position> action_sections_;
  std::set<bb::ActionId> durations_given_;
  std::vector<Delay> delays_;
};

Time SettingsReader::duration(bb::ActionId action) const {
  auto found = settings_.actions.find(action);
  return found == settings_.actions.end() ? ActionSettings{}.duration : found->second.duration;
}

void SettingsReader::read_action(const pddl::Node& section) {
  if (section.children.size() < 2) source_.fail(section, "expected '(:action NAME ...)'");
  const bb::ActionId action = find_action(source_, task_, section.children[1]);
  const std::string name = action_name(task_, action);
  if (auto [seen, inserted] = action_sections_.emplace(action, section.position); !inserted) {
    source_.fail(section,
                 "a second (:action " + name + " ...); the first is at " + at(seen->second));
  }
  static constexpr std::array<OptionSpec, 4> kOptions = {{
      {":duration", 1, false},
      {":timeout", 1, false},
      {":delay", 2, true},
      {":sense", 2, true},
  }};
  const bb::ActionSchema& schema = task_.domain.actions[action];
  ActionSettings& behaviour = settings_.actions[action];
  const std::string form = "(:action " + name + " ...)";
  std::map<std::uint32_t, const pddl::Node*> delayed, sensed;
  for (const Option& option : read_options(source_, section, 2, kOptions, form)) {
    const std::string keyword = bb::SymbolTable::fold(option.keyword->text);
    const pddl::Node& first = *option.values[0];
    if (keyword == ":duration") {
      behaviour.duration = read_positive_time(source_, first, "the duration of " + name);
      durations_given_.insert(action);
    } else if (keyword == ":timeout") {
      behaviour.timeout = read_positive_time(source_, first, "the time-out of " + name);
    } else if (keyword == ":delay") {
      const Time delay = read_time(source_, *option.values[1], "a delay");
      for (std::uint32_t effect : match_effect(source_, task_, action, first)) {
        if (auto [seen, inserted] = delayed.emplace(effect, &first); !inserted) {
          source_.fail(first, "a second :delay for " + written_effect(task_, action, effect) +
                                  "; the first is at " + at(seen->second->position));
        }
        behaviour.effect_delays[effect] = delay;
        delays_.push_back({action, option.values[1], delay,
                           "the delay of " + written_effect(task_, action, effect)});
      }
    } else {  // :sense ?parameter object
      if (!is_variable(first)) {
        source_.fail(first,
                     "expected an Ivar parameter such as '?thing', found " + describe(first));
      }
      const std::string wanted = bb::SymbolTable::fold(first.text.substr(1));
      std::vector<std::string> parameters, ivars;
      std::optional<std::uint32_t> index;
      for (std::uint32_t i = 0; i < schema.parameters.size(); ++i) {
        const std::string& parameter = task_.domain.symbols.name(schema.parameters[i].name);
        parameters.push_back("?" + parameter);
        if (parameter == wanted) index = i;
      }
      for (std::uint32_t i : schema.ivars) ivars.push_back(parameters[i]);
      if (!index) {
        source_.fail(first, "action '" + name + "' has no parameter " + describe(first) +
                                "; its parameters are " + join_names(parameters));
      }
      if (std::find(schema.ivars.begin(), schema.ivars.end(), *index) == schema.ivars.end()) {
        source_.fail(first, "parameter " + describe(first) + " of '" + name +
                                "' is not an Ivar, so the world does not reveal it; " +
                                (ivars.empty() ? "'" + name + "' has no Ivars"
                                               : "its Ivars are " + join_names(ivars)));
      }
      if (auto [seen, inserted] = sensed.emplace(*index, &first); !inserted) {
        source_.fail(first, "a second :sense for " + describe(first) + "; the first is at " +
                                at(seen->second->position));
      }
      const pddl::Node& value = *option.values[1];
      const bb::ObjectId object = find_object(source_, task_, value);
      const bb::TypeSpec& type = schema.parameters[*index].type;
      if (!task_.domain.fits(task_.problem.objects[object].types, type)) {
        source_.fail(value, "object " + describe(value) + " is not a " + type_name(task_, type) +
                                ", as parameter " + describe(first) + " of '" + name +
                                "' requires");
      }
      behaviour.sensed[*index] = object;
    }
  }
}

void SettingsReader::read_event(const pddl::Node& section) {
  if (section.children.size() != 3) {
    source_.fail(section, "expected '(:event TIME CHANGES)', found " +
                              std::to_string(section.children.size() - 1) + " values");
  }
  ScheduledEvent event;
  event.time = read_time(source_, section.children[1], "the time of the event");
  event.changes = read_ground_literals(source_, task_, section.children[2]);
  settings_.events.push_back(std::move(event));
}

void SettingsReader::read_failure(const pddl::Node& section) {
  if (section.children.size() < 2) source_.fail(section, "expected '(:failure ACTION ...)'");
  FailureRule rule;
  rule.action = find_action(source_, task_, section.children[1]);
  const std::string name = action_name(task_, rule.action);
  static constexpr std::array<OptionSpec, 6> kOptions = {{
      {":occurrence", 1, false},
      {":probability", 1, false},
      {":mode", 1, false},
      {":effects", 1, false},
      {":side-effects", 1, false},
      {":side-effect-delay", 1, false},
  }};
  const std::string form = "(:failure " + name + " ...)";
  const std::vector<Option> options = read_options(source_, section, 2, kOptions, form);
  std::map<std::string, const Option*> given;
  for (const Option& option : options) {
    given[bb::SymbolTable::fold(option.keyword->text)] = &option;
  }
  auto value = [&](const char* keyword) -> const pddl::Node* {
    auto found = given.find(keyword);
    return found == given.end() ? nullptr : found->second->values[0];
  };
  if (value(":occurrence") && value(":probability")) {
    source_.fail(*given[":probability"]->keyword,
                 form +
                     " has both :occurrence and :probability; a rule is either the n-th start "
                     "or a chance at every start");
  }
  if (const pddl::Node* occurrence = value(":occurrence")) {
    const std::uint64_t n = read_count(source_, *occurrence, "which start fails");
    if (n == 0 || n > UINT32_MAX) {
      source_.fail(*occurrence,
                   "expected which start fails (1 for the first), found " + describe(*occurrence));
    }
    rule.occurrence = static_cast<std::uint32_t>(n);
  } else if (const pddl::Node* probability = value(":probability")) {
    rule.probability = read_probability(source_, *probability);
  } else {
    source_.fail(section, form + " needs :occurrence N (the n-th start fails) or :probability P");
  }
  if (const pddl::Node* mode = value(":mode")) {
    static const std::map<std::string, FailureRule::Mode> kModes = {
        {"nothing", FailureRule::Mode::kNothing},
        {"partial", FailureRule::Mode::kPartial},
        {"side-effects", FailureRule::Mode::kSideEffects},
        {"hang", FailureRule::Mode::kHang}};
    auto found = mode->is_atom() ? kModes.find(bb::SymbolTable::fold(mode->text)) : kModes.end();
    if (found == kModes.end()) {
      source_.fail(*mode, "unknown failure mode " + describe(*mode) +
                              "; expected nothing, partial, side-effects or hang");
    }
    rule.mode = found->second;
  }
  const bool side_effects_mode = rule.mode == FailureRule::Mode::kSideEffects;
  if (const pddl::Node* effects = value(":effects")) {
    if (rule.mode == FailureRule::Mode::kNothing) {
      source_.fail(*given[":effects"]->keyword,
                   ":effects has no use in mode nothing, where no effect lands");
    }
    rule.effects = match_effects(source_, task_, rule.action, *effects);
  }
  for (const char* keyword : {":side-effects", ":side-effect-delay"}) {
    if (value(keyword) && !side_effects_mode) {
      source_.fail(*given[keyword]->keyword,
                   std::string(keyword) + " needs ':mode side-effects' in " + form);
    }
  }
  if (const pddl::Node* side_effects = value(":side-effects")) {
    rule.side_effects = read_ground_literals(source_, task_, *side_effects);
  }
  if (const pddl::Node* delay = value(":side-effect-delay")) {
    rule.side_effect_delay = read_time(source_, *delay, "the side-effect delay");
    delays_.push_back({rule.action, delay, *rule.side_effect_delay, "the side-effect delay"});
  }
  settings_.failures.push_back(std::move(rule));
}

void SettingsReader::read_random_events(const pddl::Node& section) {
  static constexpr std::array<OptionSpec, 2> kOptions = {{
      {":rate", 1, false},
      {":candidates", 1, false},
  }};
  const pddl::Node* rate = nullptr;
  const pddl::Node* candidates = nullptr;
  for (const Option& option : read_options(source_, section, 1, kOptions, "(:random-events ...)")) {
    (bb::SymbolTable::fold(option.keyword->text) == ":rate" ? rate : candidates) = option.values[0];
  }
  if (!rate) source_.fail(section, "(:random-events ...) needs :rate (changes per unit of time)");
  settings_.random_events.rate = read_time(source_, *rate, "a rate");
  if (candidates) {
    settings_.random_events.candidates = read_ground_literals(source_, task_, *candidates);
  } else if (settings_.random_events.rate > 0) {
    source_.fail(section, "(:random-events ...) with a rate > 0 needs :candidates (and ...)");
  }
}

void SettingsReader::check_delays() const {
  for (const Delay& delay : delays_) {
    const Time limit = duration(delay.action);
    if (delay.delay > limit) {
      const bool set = durations_given_.contains(delay.action);
      source_.fail(*delay.value, delay.what + " (" + delay.value->text + ") is after the end of '" +
                                     action_name(task_, delay.action) + "' (its " +
                                     (set ? "" : "default ") + "duration is " + show_time(limit) +
                                     ")");
    }
  }
}

}  // namespace

Scenario read_scenario_text(std::string_view text, const std::filesystem::path& as_file,
                            const pddl::ReadOptions& options) {
  const Source source(as_file.string());
  expect_define(source, text);
  const pddl::Node root = pddl::parse_document(text, source.file());

  Scenario scenario;
  scenario.file = as_file;
  scenario.name = read_header(source, root);

  // Sections may come in any order: collect them first, since most need the
  // task that :domain and :problem name.
  std::map<std::string_view, std::vector<const pddl::Node*>> sections;
  for (std::size_t i = 2; i < root.children.size(); ++i) {
    const pddl::Node& section = root.children[i];
    if (!section.is_list() || section.children.empty() || !is_keyword(section.children.front())) {
      source.fail(section,
                  "expected a section such as '(:domain \"FILE\")', found " + describe(section));
    }
    const std::string keyword = bb::SymbolTable::fold(section.children.front().text);
    auto spec = std::find_if(kSections.begin(), kSections.end(),
                             [&](const SectionSpec& s) { return s.keyword == keyword; });
    if (spec == kSections.end()) {
      source.fail(section,
                  "unknown section " + describe(section) + "; a scenario has " + section_list());
    }
    auto& found = sections[spec->keyword];
    if (!spec->repeatable && !found.empty()) {
      source.fail(section, "section '" + keyword + "' is given twice (first at " +
                               at(found.front()->position) + ")");
    }
    found.push_back(&section);
  }
  auto only = [&](std::string_view keyword) -> const pddl::Node* {
    auto found = sections.find(keyword);
    return found == sections.end() ? nullptr : found->second.front();
  };
  auto all = [&](std::string_view keyword) {
    auto found = sections.find(keyword);
    return found == sections.end() ? std::vector<const pddl::Node*>{} : found->second;
  };

  const std::filesystem::path base = as_file.parent_path();
  const pddl::Node* domain = only(":domain");
  const pddl::Node* problem = only(":problem");
  // Each file is checked where it is named before the next one is looked
  // for, so a mistake in (:domain ...) is not hidden by a missing (:problem).
  auto path_of = [&](const pddl::Node* section, const char* what) {
    if (!section) {
      source.fail(root.position, std::string("the scenario has no (:") + what +
                                     " \"FILE\") section; it needs one");
    }
    return read_path(source, *section, base);
  };
  scenario.domain_file = path_of(domain, "domain");
  scenario.problem_file = path_of(problem, "problem");
  const std::string domain_text = read_named_file(source, *domain, scenario.domain_file, "domain");
  const std::string problem_text =
      read_named_file(source, *problem, scenario.problem_file, "problem");
  // The domain's and problem's own errors pass through: they name their file.
  auto task = std::make_shared<bb::PlanningTask>(
      pddl::read_strings(domain_text, problem_text, scenario.domain_file.string(),
                         scenario.problem_file.string(), options));
  scenario.task = task;

  SimulationSettings& settings = scenario.settings;
  if (const pddl::Node* effectors = only(":effectors")) {
    const pddl::Node& value = single_value(source, *effectors);
    const std::uint64_t count = read_count(source, value, "a number of effectors");
    if (count == 0 || count > kMaxEffectors) {
      source.fail(value, "expected a number of effectors from 1 to " +
                             std::to_string(kMaxEffectors) + ", found " + describe(value));
    }
    settings.effectors = static_cast<std::size_t>(count);
  }
  if (const pddl::Node* seed = only(":seed")) {
    settings.seed = read_count(source, single_value(source, *seed), "a seed");
  }
  if (const pddl::Node* horizon = only(":horizon")) {
    scenario.horizon = read_positive_time(source, single_value(source, *horizon), "a horizon");
  }
  if (const pddl::Node* cycle_time = only(":cycle-time")) {
    scenario.cycle_time =
        read_time(source, single_value(source, *cycle_time), "the time of one planning cycle");
  }
  SettingsReader reader(source, *task, settings);
  for (const pddl::Node* section : all(":action")) reader.read_action(*section);
  for (const pddl::Node* section : all(":event")) reader.read_event(*section);
  for (const pddl::Node* section : all(":failure")) reader.read_failure(*section);
  if (const pddl::Node* random = only(":random-events")) reader.read_random_events(*random);
  reader.check_delays();

  // Everything validate() refuses was refused above at its place; should
  // the two ever disagree, the scenario file is still named.
  try {
    validate(*task, settings);
  } catch (const std::invalid_argument& error) {
    source.fail(root.position, std::string("the scenario does not fit its task: ") + error.what());
  }
  return scenario;
}

Scenario read_scenario(const std::filesystem::path& file, const pddl::ReadOptions& options) {
  std::string text;
  try {
    text = pddl::read_text_file(file);
  } catch (const pddl::ReadError& error) {
    pddl::Diagnostic diagnostic = error.diagnostic();
    const std::string prefix = "cannot read file: ";
    if (diagnostic.message.starts_with(prefix)) {
      diagnostic.message =
          "cannot read the scenario file: " + diagnostic.message.substr(prefix.size());
    }
    throw pddl::ReadError(std::move(diagnostic));
  }
  return read_scenario_text(text, file, options);
}

}  // namespace ipem::sim

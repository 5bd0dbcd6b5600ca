// `ipem plugins [--plugins DIR]...`: find and load every plugin and list its
// knowledge sources and strategies. Everything listed comes from the
// metadata the plugins registered, never from text kept here.

#include <spdlog/spdlog.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>
#include <variant>
#include <vector>

#include "apps/arguments.h"
#include "apps/command.h"
#include "blackboard/events.h"
#include "knowledge_sources/loader.h"
#include "knowledge_sources/registry.h"

namespace ipem::apps {
namespace {

namespace ks = ipem::knowledge_sources;
namespace fs = std::filesystem;

constexpr std::size_t kWidth = 80;

// `text` as words wrapped to kWidth columns, each line opened by `indent`.
void print_wrapped(std::ostream& out, std::string_view text, std::string_view indent) {
  std::string line;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t space = text.find(' ', start);
    const std::string_view word = text.substr(
        start, space == std::string_view::npos ? std::string_view::npos : space - start);
    start = space == std::string_view::npos ? text.size() : space + 1;
    if (word.empty()) continue;
    if (!line.empty() && indent.size() + line.size() + 1 + word.size() > kWidth) {
      out << indent << line << "\n";
      line.clear();
    }
    if (!line.empty()) line += ' ';
    line += word;
  }
  if (!line.empty()) out << indent << line << "\n";
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

void print_header(std::ostream& out, const std::string& name, const std::string& version,
                  std::string_view kind, const std::string& description,
                  const ks::PluginRecord& plugin) {
  out << "\n" << name << " " << version << " (" << kind << ")\n";
  print_wrapped(out, description, "  ");
  out << "  plugin:      " << plugin.name << " " << plugin.version << "\n"
      << "  file:        " << plugin.origin << "\n";
}

void print_options(std::ostream& out, const std::vector<ks::OptionSpec>& options) {
  if (options.empty()) {
    out << "  options:     (none)\n";
    return;
  }
  out << "  options:\n";
  for (const ks::OptionSpec& option : options) {
    out << "    " << option.name << " (" << ks::describe_option_type(option) << ", default "
        << (option.default_value.empty() ? "''" : option.default_value) << ")\n";
    print_wrapped(out, option.help, "        ");
    if (!option.agreement.empty())
      print_wrapped(out,
                    "Agrees on '" + option.agreement +
                        "': every option that does takes one value in a run; setting one sets "
                        "the others.",
                    "        ");
  }
}

void print_knowledge_source(std::ostream& out, const ks::Registry& registry,
                            const ks::KnowledgeSourceEntry& entry) {
  const ks::KnowledgeSourceInfo& info = entry.info;
  print_header(out, info.name, info.version, "knowledge source", info.description,
               registry.plugin_of(entry));
  const std::string triggers = blackboard::describe_event_mask(info.triggers);
  out << "  flaw class:  " << info.flaw_class << "\n"
      << "  triggers:    " << (triggers.empty() ? "(none)" : triggers) << "\n"
      << "  detection:   " << ks::to_string(info.detection) << "\n"
      << "  fix kinds:   " << join(info.fix_kinds) << "\n";
  // What the source does on purpose (API v4); the conformance kit holds it
  // to exactly this.
  std::vector<std::string> declared;
  if (info.may_report_dead_ends) declared.push_back("may report dead ends (flaws without fix)");
  if (info.fixes_may_keep_flaw) declared.push_back("fixes may keep their flaw");
  if (!declared.empty()) out << "  declares:    " << join(declared) << "\n";
  print_options(out, info.options);
}

void print_strategy(std::ostream& out, const ks::Registry& registry,
                    const ks::StrategyEntry& entry) {
  const ks::StrategyInfo& info = entry.info;
  print_header(out, info.name, info.version, "strategy", info.description,
               registry.plugin_of(entry));
  print_options(out, info.options);
}

void print_search_path(std::ostream& out, const std::vector<ks::SearchEntry>& search_path) {
  out << "search path:\n";
  for (const ks::SearchEntry& entry : search_path) {
    const std::string origin(ks::to_string(entry.origin));
    std::error_code error;
    out << "  " << origin << std::string(origin.size() < 18 ? 18 - origin.size() : 1, ' ')
        << entry.path.string() << (fs::exists(entry.path, error) ? "" : " (absent)") << "\n";
  }
}

std::string count(std::size_t n, std::string_view singular, std::string_view plural) {
  return std::to_string(n) + " " + std::string(n == 1 ? singular : plural);
}

// The options of `ipem plugins`, stored into `dirs`.
po::options_description plugins_options(std::vector<fs::path>& dirs) {
  po::options_description options("Options");
  options.add_options()("plugins",
                        path("DIR", [&dirs](const std::string& dir) { dirs.emplace_back(dir); }),
                        "also search DIR (a folder, or one plugin file); repeatable");
  return options;
}

void print_plugins_options(std::ostream& out) {
  std::vector<fs::path> unused;
  apps::print_options(out, plugins_options(unused));
}

std::vector<fs::path> parse_arguments(const std::vector<std::string>& args) {
  std::vector<fs::path> dirs;
  parse_command_line(args, plugins_options(dirs), [](const std::string& arg) {
    throw UsageError("unexpected argument '" + arg + "'");
  });
  return dirs;
}

int run_plugins(const std::vector<std::string>& args, CommandIo io) {
  const std::vector<fs::path> dirs = parse_arguments(args);
  const std::vector<ks::SearchEntry> search_path = ks::plugin_search_path(dirs);

  ks::Registry registry;
  ks::PluginLoader loader(registry);
  auto logger = spdlog::get("ipem");
  std::vector<ks::LoadError> errors;
  for (const ks::LoadResult& result : loader.load(search_path)) {
    if (const auto* error = std::get_if<ks::LoadError>(&result)) {
      errors.push_back(*error);
    } else if (logger) {
      const auto& loaded = std::get<ks::LoadedPlugin>(result);
      logger->debug("loaded plugin {} {} from {}", loaded.name, loaded.version,
                    loaded.path.string());
    }
  }

  print_search_path(io.out, search_path);
  io.out << "\nplugins: " << registry.plugins().size() << " loaded ("
         << count(registry.knowledge_sources().size(), "knowledge source", "knowledge sources")
         << ", " << count(registry.strategies().size(), "strategy", "strategies") << "), "
         << errors.size() << " refused\n";
  for (const ks::KnowledgeSourceEntry& entry : registry.knowledge_sources())
    print_knowledge_source(io.out, registry, entry);
  for (const ks::StrategyEntry& entry : registry.strategies())
    print_strategy(io.out, registry, entry);

  for (const ks::LoadError& error : errors) io.err << error.message() << "\n";
  return errors.empty() ? kExitOk : kExitBadInput;
}

}  // namespace

Command plugins_command() {
  return Command{
      "plugins",
      "List the plugins found and what each provides",
      "ipem plugins [--plugins DIR]...",
      "Searches, in order, the build's plugin folder (not for an installed ipem),\n"
      "<exe dir>/../lib/ipem/plugins, every folder of IPEM_PLUGIN_PATH (':'-separated)\n"
      "and each --plugins DIR, loads every plugin file there and lists each knowledge\n"
      "source and strategy: version, plugin, file, flaw class, triggering events, fix\n"
      "kinds and options with type, default and help. A file that is refused is reported\n"
      "on stderr as 'FILE: REASON' and makes the exit status 2; the others are still\n"
      "listed.\n",
      &print_plugins_options,
      &run_plugins};
}

}  // namespace ipem::apps

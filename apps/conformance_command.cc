// `ipem conformance [--domain D --problem P]... [--plugins DIR]... [--threads N,M]
// [--detect-budget MS] [--run-cycles N] [--run-time MS] [--no-project-domains]
// PLUGIN_FILE...`: the standard
// checks of the conformance kit (docs/conformance.md) on each plugin file.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>
#include <variant>
#include <vector>

#include "apps/arguments.h"
#include "apps/command.h"
#include "apps/examples_dir.h"
#include "conformance/conformance.h"
#include "knowledge_sources/loader.h"

namespace ipem::apps {
namespace {

namespace fs = std::filesystem;
namespace conf = ipem::conformance;

struct Arguments {
  conf::Options options;
  std::vector<fs::path> files;
  std::vector<std::string> domains;
  std::vector<std::string> problems;
  bool any_plugins_option = false;
  bool no_project_domains = false;
};

int positive(const std::string& text) {
  std::size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < 1)
    throw BadValue("wants a positive integer, not '" + text + "'");
  return value;
}

// The module files of `dir`, by name, as the loader would take them.
std::vector<fs::path> plugin_files(const fs::path& dir) {
  std::error_code error;
  if (!fs::exists(dir, error)) throw UsageError("--plugins " + dir.string() + ": no such folder");
  if (!fs::is_directory(dir, error)) return {dir};
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error))
    if (entry.path().extension() == knowledge_sources::plugin_suffix())
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string milliseconds(std::chrono::milliseconds time) { return std::to_string(time.count()); }

// Every option of `ipem conformance`, stored into `parsed`.
po::options_description conformance_options(Arguments& parsed) {
  conf::Options& options = parsed.options;
  std::string threads;
  for (int n : options.threads) threads += (threads.empty() ? "" : ",") + std::to_string(n);
  po::options_description description("Options");
  description.add_options()  //
      ("domain", list("D", parsed.domains),
       "with --problem: also generate sample plans from this task; repeatable")             //
      ("problem", list("P", parsed.problems), "the problem of the --domain given with it")  //
      ("no-project-domains", flag(parsed.no_project_domains), "only from the tasks given")  //
      ("plugins",
       path("DIR",
            [&parsed](const std::string& dir) {
              parsed.any_plugins_option = true;
              for (const fs::path& file : plugin_files(dir)) parsed.files.push_back(file);
            }),
       "check every plugin file in DIR (or DIR itself, a file)")  //
      ("threads",
       text("N,M",
            [&options](const std::string& value) {
              options.threads.clear();
              std::stringstream list(value);
              for (std::string part; std::getline(list, part, ',');)
                options.threads.push_back(positive(part));
              if (options.threads.empty()) throw BadValue("needs a list like 1,2");
            })
           ->default_value(threads),
       "the thread counts detect must agree across")  //
      ("detect-budget",
       text("MS",
            [&options](const std::string& value) {
              options.detect_budget = std::chrono::milliseconds(positive(value));
            })
           ->default_value(milliseconds(conf::kDefaultDetectBudget)),
       "the detect budget on the large plan (skipped in sanitizer builds unless given)")  //
      ("run-cycles",
       text("N",
            [&options](const std::string& value) {
              options.run_cycles = static_cast<std::uint64_t>(positive(value));
            })
           ->default_value(std::to_string(options.run_cycles)),
       "cycles per planning run of a strategy")  //
      ("run-time",
       text("MS",
            [&options](const std::string& value) {
              options.run_time = std::chrono::milliseconds(positive(value));
            })
           ->default_value(milliseconds(conf::kDefaultRunTime)),
       "wall time per planning run (10 times that and not enforced in sanitizer builds unless "
       "given)");
  return description;
}

void print_conformance_options(std::ostream& out) {
  Arguments unused;
  print_options(out, conformance_options(unused));
}

Arguments parse(const std::vector<std::string>& args) {
  Arguments parsed;
  parse_command_line(args, conformance_options(parsed),
                     [&parsed](const std::string& file) { parsed.files.emplace_back(file); });
  parsed.options.project_tasks = !parsed.no_project_domains;
  if (parsed.domains.size() != parsed.problems.size())
    throw UsageError("every --domain needs its --problem, and the other way round");
  for (std::size_t i = 0; i < parsed.domains.size(); ++i)
    parsed.options.tasks.push_back({parsed.domains[i], parsed.problems[i]});
  if (parsed.files.empty() && !parsed.any_plugins_option) throw UsageError("no PLUGIN_FILE given");
  return parsed;
}

int run_conformance(const std::vector<std::string>& args, CommandIo io) {
  const Arguments arguments = parse(args);
  try {
    // Bad files are refused before the sample plans are made.
    for (const fs::path& file : arguments.files) {
      std::error_code error;
      if (!fs::exists(file, error)) throw conf::InputError(file.string() + ": no such file");
      knowledge_sources::Registry registry;
      knowledge_sources::PluginLoader loader(registry);
      const knowledge_sources::LoadResult loaded = loader.load_file(file);
      if (const auto* failure = std::get_if<knowledge_sources::LoadError>(&loaded))
        throw conf::InputError(failure->message());
    }
    // An installed ipem samples its own prefix's domains, not a source
    // tree that may be gone.
    conf::set_project_domains_dir(examples_dir() / "domains");
    const conf::Kit kit(arguments.options);
    // Every report is made before any is printed: a file that fails late
    // still gives status 2 and no half output.
    std::vector<conf::Report> reports;
    for (const fs::path& file : arguments.files) reports.push_back(kit.check(file));
    bool passed = true;
    for (std::size_t i = 0; i < reports.size(); ++i) {
      if (i > 0) io.out << "\n";
      reports[i].print(io.out);
      passed = passed && reports[i].passed();
    }
    return passed ? kExitOk : kExitInternalError;
  } catch (const conf::InputError& e) {
    io.err << "ipem conformance: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace

Command conformance_command() {
  return Command{
      "conformance",
      "Run the standard checks on knowledge source and strategy plugins",
      "ipem conformance [--domain D --problem P]... [--plugins DIR]... [--threads N,M]\n"
      "                        [--detect-budget MS] [--run-cycles N] [--run-time MS]\n"
      "                        [--no-project-domains] PLUGIN_FILE...",
      "Loads each plugin file on its own and checks each knowledge source and strategy in\n"
      "it on partial plans generated by the built-in planner from the project's example\n"
      "domains (and from each --domain/--problem pair): metadata and option defaults;\n"
      "detect const, deterministic and the same for every thread count and every split of\n"
      "the steps into blocks; every flaw has a fix (unless declared may_report_dead_ends);\n"
      "every fix keeps the plan well-formed, removes its flaw (unless declared\n"
      "fixes_may_keep_flaw) and is undone exactly; no exception escapes; no event outside\n"
      "the triggers changes the flaws, and an anchored source names every step whose flaws\n"
      "changed; detect within its budget on a plan of 1000 steps; for a strategy,\n"
      "prefer a deterministic strict weak ordering and every call accepting flaw classes it\n"
      "does not know, and planning each task (the built-in knowledge sources, bounded\n"
      "runs) with valid plans and the same decisions run after run and for every thread\n"
      "count. Knowledge sources are checked again with each other legal value of each\n"
      "option. Prints one line per check, PASS or FAIL with the reasons, and which\n"
      "flaw classes the sample plans covered (docs/conformance.md).\n\n"
      "Exit status: 0 when every check passes, 1 when one fails, 2 on bad input (a missing\n"
      "file, a file that is not a plugin, a task that cannot be read).\n",
      &print_conformance_options,
      &run_conformance};
}

}  // namespace ipem::apps

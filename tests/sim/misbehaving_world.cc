// A test-only world that breaks docs/effector-protocol.md on purpose, so the
// process effector's tests, and `ipem run`'s (tests/apps), can check every
// way it copes. It is the reference WorldServer with one misbehaviour,
// chosen by the first argument, MODE or MODE@N: the misbehaviour comes at
// the N-th start or advance (default the first), so that it can strike in
// the middle of a run.
//
//   malformed-lines    the advance opens with lines of every malformed
//                      kind, then answers properly
//   oversized-line     the advance opens with a 64 KiB line
//   die-after-start    exits with status 3 right after answering the start
//   die-mid-advance    the advance reports its observations, then exits
//                      with status 4 before its "now"
//   hang-on-advance    the advance reports its observations, then sleeps
//   garbage-on-advance the advance reports its observations, then writes
//                      lines that are not JSON, without end
//   flood-on-advance   the advance reports its observations, then repeats
//                      a well-formed observation without end
//   fork-and-hang      at the advance, starts a child that sleeps with the
//                      world's stdout open, then sleeps itself
//   close-stdout       closes its stdout after answering the start
//   no-hello           says nothing, reads until end of input
//   bad-hello          says hello in protocol 99
//
//   ipem-test-misbehaving-world MODE[@N] [--tag=TEXT] DOMAIN PROBLEM
//                               [ipem-sim-world options]
//
// --tag is ignored: it marks the process (and its children) in the process
// table, so that a test can check that none is left behind.

#include <unistd.h>

#include <chrono>
#include <exception>
#include <iostream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pddl/reader.h"
#include "sim/world_process/world_server.h"

namespace {

using json = nlohmann::ordered_json;

const char* const kMalformedLines[] = {
    "this is not JSON",
    "[1, 2, 3]",
    R"({"no_type": true})",
    R"({"type": "wibble"})",
    R"({"type": "deleted", "time": 0.5})",
    R"({"type": "added", "time": "soon", "fact": ["clear", "a"]})",
    R"({"type": "added", "time": 0.5, "fact": ["levitating", "a"]})",
    R"({"type": "added", "time": 0.5, "fact": ["on", "a"]})",
    R"({"type": "added", "time": 0.5, "fact": ["clear", "zz"]})",
    R"({"type": "added", "time": -1, "fact": ["clear", "a"]})",
    R"({"type": "finished", "time": 0.5, "execution": 99})",
    R"({"type": "started", "execution": 1, "effector": 0})",
};

void write(const std::vector<json>& lines, std::size_t count) {
  for (std::size_t i = 0; i < count && i < lines.size(); ++i) std::cout << lines[i].dump() << '\n';
  std::cout << std::flush;
}

void drain_input() {
  std::string line;
  while (std::getline(std::cin, line)) {
  }
}

// "hang-on-advance@3" -> {"hang-on-advance", 3}.
std::pair<std::string, int> parse_mode(const std::string& argument) {
  const std::size_t at = argument.find('@');
  if (at == std::string::npos) return {argument, 1};
  return {argument.substr(0, at), std::stoi(argument.substr(at + 1))};
}

[[noreturn]] void sleep_forever() {
  for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  std::vector<std::string> arguments(argv + 2, argv + argc);
  if (!arguments.empty() && arguments.front().starts_with("--tag="))
    arguments.erase(arguments.begin());
  try {
    const auto [mode, strike] = parse_mode(argv[1]);
    const auto command_line = ipem::sim::parse_world_command_line(arguments);
    const auto task = ipem::pddl::read_files(command_line.domain, command_line.problem);
    ipem::sim::WorldServer server(task, ipem::sim::world_settings(task, command_line));
    if (mode == "no-hello") {
      drain_input();
      return 0;
    }
    json hello = server.hello();
    if (mode == "bad-hello") hello["protocol"] = 99;
    std::cout << hello.dump() << '\n' << std::flush;
    int starts = 0;
    int advances = 0;
    std::string line;
    std::string problem;
    while (!server.done() && std::getline(std::cin, line)) {
      const json request = json::parse(line, nullptr, false);
      const std::vector<json> answers = server.answer(request, problem);
      const std::string type = request.value("type", "");
      if (type == "start" && ++starts == strike) {
        if (mode == "die-after-start") {
          write(answers, answers.size());
          return 3;
        }
        if (mode == "close-stdout") {
          write(answers, answers.size());
          ::close(STDOUT_FILENO);
          drain_input();
          return 0;
        }
      }
      if (type == "advance" && ++advances == strike) {
        if (mode == "malformed-lines") {
          for (const char* bad : kMalformedLines) std::cout << bad << '\n';
        } else if (mode == "oversized-line") {
          std::cout << std::string(64 * 1024, 'x') << '\n';
        } else if (mode == "die-mid-advance") {
          write(answers, answers.size() - 1);  // everything but the "now"
          return 4;
        } else if (mode == "hang-on-advance") {
          write(answers, answers.size() - 1);
          sleep_forever();
        } else if (mode == "garbage-on-advance") {
          write(answers, answers.size() - 1);
          for (;;) std::cout << "garbage, not JSON\n";
        } else if (mode == "flood-on-advance") {
          write(answers, answers.size() - 1);
          // A fact of the task, named as it is on the wire.
          const auto& domain = task.domain;
          json flood = {{"type", "deleted"}, {"time", request.value("until", 0.0)}};
          json fact = json::array({domain.symbols.name(domain.predicates[0].name)});
          for (std::size_t i = 0; i < domain.predicates[0].parameters.size(); ++i)
            fact.push_back(domain.symbols.name(task.problem.objects[0].name));
          flood["fact"] = fact;
          const std::string text = flood.dump();
          for (;;) std::cout << text << '\n';
        } else if (mode == "fork-and-hang") {
          write(answers, answers.size() - 1);
          if (::fork() == 0) sleep_forever();  // the child keeps stdout open
          sleep_forever();
        }
      }
      write(answers, answers.size());
    }
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "ipem-test-misbehaving-world: " << error.what() << '\n';
    return 2;
  }
}

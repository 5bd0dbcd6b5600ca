// A test-only world that breaks docs/effector-protocol.md on purpose, so the
// process effector's tests can check every way it copes. It is the reference
// WorldServer with one misbehaviour, chosen by the first argument:
//
//   malformed-lines  the first advance opens with lines of every malformed
//                    kind, then answers properly
//   oversized-line   the first advance opens with a 64 KiB line
//   die-after-start  exits with status 3 right after answering the first start
//   die-mid-advance  the first advance reports its observations, then exits
//                    with status 4 before its "now"
//   hang-on-advance  the first advance reports its observations, then sleeps
//   close-stdout     closes its stdout after answering the first start
//   no-hello         says nothing, reads until end of input
//   bad-hello        says hello in protocol 99
//
//   ipem-test-misbehaving-world MODE DOMAIN PROBLEM [ipem-sim-world options]

#include <unistd.h>

#include <chrono>
#include <exception>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "blackboard/pddl/reader.h"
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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string mode = argv[1];
  try {
    const auto command_line =
        ipem::sim::parse_world_command_line(std::vector<std::string>(argv + 2, argv + argc));
    const auto task = ipem::pddl::read_files(command_line.domain, command_line.problem);
    ipem::sim::WorldServer server(task, ipem::sim::world_settings(task, command_line));
    if (mode == "no-hello") {
      drain_input();
      return 0;
    }
    json hello = server.hello();
    if (mode == "bad-hello") hello["protocol"] = 99;
    std::cout << hello.dump() << '\n' << std::flush;
    bool first_start = true;
    bool first_advance = true;
    std::string line;
    std::string problem;
    while (!server.done() && std::getline(std::cin, line)) {
      const json request = json::parse(line, nullptr, false);
      const std::vector<json> answers = server.answer(request, problem);
      const std::string type = request.value("type", "");
      if (type == "start" && first_start) {
        first_start = false;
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
      if (type == "advance" && first_advance) {
        first_advance = false;
        if (mode == "malformed-lines") {
          for (const char* bad : kMalformedLines) std::cout << bad << '\n';
        } else if (mode == "oversized-line") {
          std::cout << std::string(64 * 1024, 'x') << '\n';
        } else if (mode == "die-mid-advance") {
          write(answers, answers.size() - 1);  // everything but the "now"
          return 4;
        } else if (mode == "hang-on-advance") {
          write(answers, answers.size() - 1);
          for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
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

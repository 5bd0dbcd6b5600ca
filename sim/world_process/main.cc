// ipem-sim-world: the simulator as an external world, speaking
// docs/effector-protocol.md over stdin and stdout. The reference
// implementation of the protocol, and the program the process effector's
// tests drive.
//
//   ipem-sim-world DOMAIN PROBLEM [--effectors N] [--duration D]
//                  [--sense ACTION:PARAMETER=OBJECT]...

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "pddl/reader.h"
#include "sim/world_process/world_server.h"

int main(int argc, char** argv) {
  const std::string program = "ipem-sim-world";
  try {
    const ipem::sim::WorldCommandLine command_line =
        ipem::sim::parse_world_command_line(std::vector<std::string>(argv + 1, argv + argc));
    const ipem::blackboard::PlanningTask task =
        ipem::pddl::read_files(command_line.domain, command_line.problem);
    ipem::sim::WorldServer server(task, ipem::sim::world_settings(task, command_line));
    return ipem::sim::serve(server, std::cin, std::cout, std::cerr, program);
  } catch (const std::exception& error) {
    std::cerr << program << ": " << error.what() << '\n'
              << "usage: " << program
              << " DOMAIN PROBLEM [--effectors N] [--duration D]"
                 " [--sense ACTION:PARAMETER=OBJECT]...\n";
    return 2;
  }
}

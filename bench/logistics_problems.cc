#include "bench/logistics_problems.h"

#include <algorithm>
#include <sstream>
#include <vector>

namespace ipem::bench {
namespace {

namespace bb = blackboard;

struct City {
  std::string name;
  std::vector<std::string> locations;  // the airport first
};

std::string generate(int packages, int seed) {
  std::mt19937 random(static_cast<std::uint32_t>(seed * 7919 + packages * 31 + 1));
  const int cities = 2 + packages / 5;
  const int airplanes = 1 + packages / 10;
  std::vector<City> map;
  std::vector<std::string> everywhere, airports;
  for (int c = 1; c <= cities; ++c) {
    City city{"city" + std::to_string(c), {}};
    city.locations.push_back(city.name + "-airport");
    const int others = std::uniform_int_distribution<int>(1, 2)(random);
    for (int l = 1; l <= others; ++l)
      city.locations.push_back(city.name + "-place" + std::to_string(l));
    airports.push_back(city.locations.front());
    everywhere.insert(everywhere.end(), city.locations.begin(), city.locations.end());
    map.push_back(std::move(city));
  }
  std::ostringstream out;
  out << "(define (problem logistics-" << packages << "-" << seed << ") (:domain logistics)\n"
      << " (:objects";
  for (const City& city : map) out << " " << city.name;
  out << " - city\n  ";
  for (const std::string& airport : airports) out << " " << airport;
  out << " - airport\n  ";
  for (const City& city : map)
    for (std::size_t l = 1; l < city.locations.size(); ++l) out << " " << city.locations[l];
  out << " - location\n  ";
  for (int t = 1; t <= cities; ++t) out << " truck" << t;
  out << " - truck\n  ";
  for (int a = 1; a <= airplanes; ++a) out << " plane" << a;
  out << " - airplane\n  ";
  for (int p = 1; p <= packages; ++p) out << " package" << p;
  out << " - package)\n (:init";
  for (const City& city : map)
    for (const std::string& location : city.locations)
      out << " (in-city " << location << " " << city.name << ")";
  for (int t = 1; t <= cities; ++t)
    out << " (at truck" << t << " " << pick(map[t - 1].locations, random) << ")";
  for (int a = 1; a <= airplanes; ++a)
    out << " (at plane" << a << " " << pick(airports, random) << ")";
  std::vector<std::string> goals;
  for (int p = 1; p <= packages; ++p) {
    const std::string& from = pick(everywhere, random);
    std::string to = from;
    while (to == from) to = pick(everywhere, random);
    out << " (at package" << p << " " << from << ")";
    goals.push_back("(at package" + std::to_string(p) + " " + to + ")");
  }
  out << ")\n (:goal (and";
  for (const std::string& goal : goals) out << " " << goal;
  out << ")))\n";
  return out.str();
}

class LogisticsFamily final : public ProblemFamily {
 public:
  std::string_view name() const override { return "logistics"; }
  std::string_view domain_file() const override { return "examples/domains/logistics/domain.pddl"; }
  std::string_view size_unit() const override { return "packages"; }
  int min_size() const override { return 1; }
  std::vector<int> default_effectors() const override { return {2, 4}; }
  std::string generate_problem(int size, int seed) const override { return generate(size, seed); }

  std::optional<WorldEvent> third_party_move(const bb::PlanningTask& task, const WorldState& state,
                                             const std::set<bb::ObjectId>& busy,
                                             std::mt19937& random) const override {
    const bb::PredicateId at = predicate_named(task, "at");
    const bb::PredicateId in_city = predicate_named(task, "in-city");
    std::vector<bb::ObjectId> locations;
    for (const bb::GroundAtom* atom : atoms_of(state, in_city)) locations.push_back(atom->args[0]);
    std::sort(locations.begin(), locations.end());
    // Packages lying somewhere (not in a vehicle): the `at` atoms whose
    // object is a package.
    std::vector<const bb::GroundAtom*> lying;
    for (const bb::GroundAtom* atom : atoms_of(state, at))
      if (is_a(task, atom->args[0], "package") && !busy.contains(atom->args[0]))
        lying.push_back(atom);
    if (lying.empty() || locations.size() < 2) return std::nullopt;
    const bb::GroundAtom& where = *pick(lying, random);
    bb::ObjectId to = where.args[1];
    while (to == where.args[1]) to = pick(locations, random);
    WorldEvent event;
    event.removed.push_back(where);
    event.added.push_back({at, {where.args[0], to}});
    event.text = "carry " + object_name(task, where.args[0]) + " from " +
                 object_name(task, where.args[1]) + " to " + object_name(task, to);
    return event;
  }
};

}  // namespace

const ProblemFamily& logistics_family() {
  static const LogisticsFamily family;
  return family;
}

}  // namespace ipem::bench

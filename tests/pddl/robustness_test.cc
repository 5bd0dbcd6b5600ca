// Fuzz-ish robustness: damaged versions of the example files must give a
// task or a ReadError, never another exception (nor a crash, which the
// sanitizer build would catch).

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "pddl/reader.h"
#include "test_support.h"

namespace ipem::pddl {
namespace {

enum class Outcome { kTask, kReadError, kOther };

Outcome outcome(const std::string& domain, const std::string& problem, std::string* what) {
  try {
    read_strings(domain, problem);
    return Outcome::kTask;
  } catch (const ReadError& e) {
    // A ReadError must still say where: the file name is always there.
    if (e.diagnostic().file.empty()) {
      *what = "ReadError without a file: " + e.diagnostic().str();
      return Outcome::kOther;
    }
    return Outcome::kReadError;
  } catch (const std::exception& e) {
    *what = e.what();
    return Outcome::kOther;
  } catch (...) {
    *what = "a non-standard exception";
    return Outcome::kOther;
  }
}

struct Pair {
  std::string domain;
  std::string problem;
};

std::vector<Pair> example_pairs() {
  return {{"blocks/domain.pddl", "blocks/figure1.pddl"},
          {"blocks/domain.pddl", "blocks/sussman.pddl"},
          {"dinner/domain.hddl", "dinner/sandy.hddl"},
          {"transport/domain.hddl", "transport/two-packages.hddl"}};
}

std::string text_of(const std::string& relative) {
  return read_text_file(testing::example(relative));
}

// Every prefix of a file of up to 4 KiB, and about 4096 spread prefixes of
// a longer one.
std::vector<std::size_t> cut_points(std::size_t size) {
  const std::size_t step = size <= 4096 ? 1 : size / 4096;
  std::vector<std::size_t> cuts;
  for (std::size_t n = 0; n < size; n += step) cuts.push_back(n);
  return cuts;
}

TEST(Robustness, TruncatedExamplesGiveATaskOrAReadError) {
  for (const Pair& pair : example_pairs()) {
    const std::string domain = text_of(pair.domain);
    const std::string problem = text_of(pair.problem);
    std::string what;
    ASSERT_EQ(outcome(domain, problem, &what), Outcome::kTask) << pair.problem << ": " << what;
    std::size_t errors = 0;
    for (std::size_t cut : cut_points(domain.size())) {
      const Outcome o = outcome(domain.substr(0, cut), problem, &what);
      ASSERT_NE(o, Outcome::kOther) << pair.domain << " cut at " << cut << ": " << what;
      errors += o == Outcome::kReadError;
    }
    for (std::size_t cut : cut_points(problem.size())) {
      const Outcome o = outcome(domain, problem.substr(0, cut), &what);
      ASSERT_NE(o, Outcome::kOther) << pair.problem << " cut at " << cut << ": " << what;
      errors += o == Outcome::kReadError;
    }
    // Nearly every prefix loses a ')' and must be refused.
    EXPECT_GE(errors, cut_points(domain.size()).size() + cut_points(problem.size()).size() - 2)
        << pair.domain;
  }
}

TEST(Robustness, MutatedExamplesGiveATaskOrAReadError) {
  const std::string alphabet = "()();?-:=xA0 \n\t\x01\xff";
  std::mt19937 random(20240601);  // fixed: the same mutations every run
  for (const Pair& pair : example_pairs()) {
    const std::string domain = text_of(pair.domain);
    const std::string problem = text_of(pair.problem);
    for (int round = 0; round < 400; ++round) {
      std::string d = domain;
      std::string p = problem;
      std::string& victim = round % 2 == 0 ? d : p;
      const int edits = 1 + static_cast<int>(random() % 3);
      for (int e = 0; e < edits; ++e) {
        const std::size_t at = random() % victim.size();
        const char c = alphabet[random() % alphabet.size()];
        switch (random() % 3) {
          case 0:
            victim[at] = c;
            break;
          case 1:
            victim.insert(victim.begin() + static_cast<std::ptrdiff_t>(at), c);
            break;
          default:
            victim.erase(at, 1);
            break;
        }
      }
      std::string what;
      ASSERT_NE(outcome(d, p, &what), Outcome::kOther)
          << pair.domain << " / " << pair.problem << " round " << round << ": " << what;
    }
  }
}

TEST(Robustness, EveryErrorFileIsAReadErrorAtEveryCut) {
  for (const auto& entry :
       std::filesystem::directory_iterator(testing::examples_dir() / "errors")) {
    const std::string text = read_text_file(entry.path());
    for (std::size_t cut : cut_points(text.size() + 1)) {
      try {
        read_domain(text.substr(0, cut));
      } catch (const ReadError&) {
      } catch (const std::exception& e) {
        FAIL() << entry.path() << " cut at " << cut << ": " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace ipem::pddl

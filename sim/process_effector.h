#pragma once
// An Effector whose world is another program: a robot bridge, a script, the
// project's own `ipem-sim-world`. The program is spawned (no shell) and
// spoken to in line-delimited JSON over its stdin and stdout, as
// docs/effector-protocol.md defines; its stderr is ours. Names, not ids, go
// over the wire, so the program needs no knowledge of ipem's numbering.
//
// What happens when the program misbehaves:
// - Thrown at construction (std::runtime_error naming the command): the
//   program cannot be started (missing, not executable), or the handshake
//   fails: it exits, closes its stdout or stays silent before its hello, or
//   its hello is unusable (another protocol version, a missing field, an
//   action of the task without a time-out). Without a hello there is no
//   effector to speak of.
// - Skipped with a warning (warnings(), and the spdlog logger "ipem" when
//   one is registered): a line that is not JSON, not an object, of an
//   unknown type, with a missing or ill-typed field, naming an unknown
//   predicate, object or action, of the wrong arity, whose time goes
//   backwards, that is longer than `max_line_bytes`, or that is not expected
//   now (an observation outside an advance, an answer to another request).
//   The run goes on; each warning names the program, the line number of its
//   output and the reason. Only the first `max_kept_warnings` are kept and
//   logged; warning_count() counts them all.
// - The failed state (failure() says why): after construction, the program
//   exits, closes its stdout, or leaves a request unanswered for longer than
//   `response_timeout`; or it babbles (more than `max_unusable_lines`
//   skipped lines while one answer is awaited) or floods its output (more
//   than `max_answer_lines` lines of any kind for one answer). The call in
//   progress returns what it had already read (advance_until every
//   observation received: nothing observed is lost), except after a flood,
//   whose answer is dropped whole; the program is killed, with its process
//   group (what it started goes too), and reaped at once; every later call
//   answers at once without the program: start refuses with
//   kNoFreeEffector, cancel returns false, advance_until returns nothing,
//   free_effectors() is 0 and next_event_time() none.
// No call ever blocks for longer than the time-outs, no output the program
// writes grows memory without bound, and a program that dies while being
// written to never takes the host with it (no SIGPIPE death).
//
// Not thread-safe: one executive drives one effector.

#include <sys/types.h>

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "blackboard/schema.h"
#include "sim/effector.h"
#include "sim/process_channel.h"
#include "sim/process_wire.h"

namespace ipem::sim {

struct ProcessEffectorOptions {
  // Seconds of wall clock to wait for the program's hello.
  double hello_timeout = 10.0;
  // Seconds of silence allowed while an answer is awaited; every line read
  // starts the wait again, so a long advance that keeps reporting is fine.
  double response_timeout = 10.0;
  // A longer line of the program's output is skipped with a warning.
  std::size_t max_line_bytes = 1 << 20;
  // Seconds the destructor gives the program to exit after `bye` before it
  // is killed; also how long a program whose output ended is given to exit,
  // so that the failure can say how it ended.
  double exit_grace = 1.0;
  // While one answer is awaited: more unusable lines (each skipped with a
  // warning) than this, and the program babbles; more lines of any kind
  // than this, and it floods its output. Either way the effector fails.
  std::size_t max_unusable_lines = 100;
  std::size_t max_answer_lines = 100'000;
  // Warnings kept in warnings() (and logged); later ones are only counted.
  std::size_t max_kept_warnings = 1000;
};

class ProcessEffector : public Effector {
 public:
  // Spawns `command` (command[0] is looked up on PATH) and waits for its
  // hello. `task` must outlive the effector; names on the wire are resolved
  // against it. Throws std::invalid_argument for an empty command and
  // std::runtime_error as described above.
  ProcessEffector(const blackboard::PlanningTask& task, std::vector<std::string> command,
                  ProcessEffectorOptions options = {});
  // Says bye, gives the program `exit_grace` to exit, then kills it; always
  // reaps it.
  ~ProcessEffector() override;
  ProcessEffector(const ProcessEffector&) = delete;
  ProcessEffector& operator=(const ProcessEffector&) = delete;

  Time now() const override { return now_; }
  std::size_t effector_count() const override { return effectors_; }
  std::size_t free_effectors() const override;
  StartResult start(const GroundAction& action) override;
  Time timeout(blackboard::ActionId action) const override;
  bool cancel(ExecutionId execution) override;
  std::optional<Time> next_event_time() const override;
  std::vector<Observation> advance_until(Time until) override;
  std::optional<std::string> failure() const override { return failure_; }

  // The first max_kept_warnings lines skipped, oldest first, each "PROGRAM:
  // line N: reason"; warning_count() counts them all.
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::size_t warning_count() const { return warning_count_; }
  // The program's process id while it runs; -1 once it has been reaped.
  pid_t pid() const { return channel_.pid(); }

 private:
  using Deadline = ProcessChannel::Deadline;
  struct Running {
    std::size_t effector = 0;
    blackboard::ActionId action = 0;
  };

  // The next line of output within the size limit, warning of each one over
  // it; none once failed (the output ended, the deadline passed), with
  // `awaiting` naming the request in the failure.
  std::optional<std::string> read_line(Deadline deadline, const std::string& awaiting);
  // Counts a line of the current answer; fails the effector (a flood) and
  // returns true past max_answer_lines.
  bool over_line_limit(const std::string& awaiting);
  // The next line that is a JSON object with a known "type", skipping (with
  // a warning) every line that is not; none on failure. Skipped lines do not
  // extend the deadline, so a program that only babbles still times out.
  std::optional<nlohmann::json> read_message(Deadline deadline, const std::string& awaiting);
  // False, with the effector failed, when the program did not take it.
  bool send(const nlohmann::ordered_json& message, const std::string& what);
  void handshake();
  // Throws wire::WireError with the reason a line is unusable.
  Observation parse_observation(const nlohmann::json& message, Time until) const;
  void unexpected(const std::string& type, const std::string& awaiting);
  void warn(const std::string& reason);
  void fail(const std::string& reason);
  // How the program ended, given `exit_grace` to end and reaped when it has:
  // "exited with status 3", or `otherwise` while it still runs.
  std::string ending(const std::string& otherwise);
  std::string where() const;  // "PROGRAM: line N"

  const blackboard::PlanningTask& task_;
  ProcessEffectorOptions options_;
  wire::Names names_;       // names on the wire to ids
  ProcessChannel channel_;  // the program, its pipes and its unread output
  std::optional<std::string> failure_;
  std::vector<std::string> warnings_;
  std::size_t warning_count_ = 0;
  // The answer being read: its lines and unusable lines so far (reset by
  // each request sent), what it answers, and whether it flooded.
  std::size_t answer_lines_ = 0;
  std::size_t answer_unusable_ = 0;
  const std::string* awaiting_ = nullptr;
  bool flooded_ = false;

  std::size_t effectors_ = 0;
  std::vector<Time> timeouts_;  // per ActionId
  Time now_ = 0;
  Time last_observed_ = 0;  // no observation may be earlier
  std::optional<Time> next_;
  ExecutionId next_execution_ = 1;  // every id below it was started
  std::map<ExecutionId, Running> running_;
};

}  // namespace ipem::sim

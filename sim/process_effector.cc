#include "sim/process_effector.h"

#include "sim/process_wire.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include <spdlog/spdlog.h>

namespace ipem::sim {

namespace bb = ipem::blackboard;
using json = nlohmann::json;

namespace {

using wire::get_next;
using wire::get_string;
using wire::get_time;
using wire::get_unsigned;
using wire::number;
using wire::required;
// Why a line of the program's output cannot be used; caught where the line
// is read, turned into a warning, and the line skipped.
using Malformed = wire::WireError;

constexpr int kProtocol = 1;

constexpr auto deadline_after = &ProcessChannel::deadline_after;

// Checked here rather than left to ProcessChannel so that the message names
// the class the caller constructed.
std::vector<std::string> nonempty(std::vector<std::string> command) {
  if (command.empty() || command[0].empty()) {
    throw std::invalid_argument("ProcessEffector: empty command");
  }
  return command;
}

}  // namespace

ProcessEffector::ProcessEffector(const bb::PlanningTask& task, std::vector<std::string> command,
                                 ProcessEffectorOptions options)
    : task_(task),
      options_(options),
      names_(task),
      channel_(nonempty(std::move(command)), options.max_line_bytes) {
  // A handshake that throws leaves no child behind: channel_ is already
  // constructed, so its destructor kills and reaps the program.
  handshake();
}

ProcessEffector::~ProcessEffector() {
  if (channel_.pid() > 0 && !failure_) {
    const Deadline deadline = deadline_after(options_.exit_grace);
    channel_.write_line(json{{"type", "bye"}}.dump(), deadline);
    channel_.close_input();  // EOF: a program that missed the bye still ends
    channel_.wait_for_exit(deadline);
  }
  channel_.kill();
}

void ProcessEffector::handshake() {
  const Deadline deadline = deadline_after(options_.hello_timeout);
  std::optional<json> hello;
  while ((hello = read_message(deadline, "its hello"))) {
    if ((*hello)["type"] == "hello") break;
    unexpected((*hello)["type"].get<std::string>(), "its hello");
  }
  if (!hello) throw std::runtime_error(*failure_);
  const std::string at = where() + ": hello: ";
  try {
    const json& protocol = required(*hello, "protocol");
    if (!protocol.is_number_integer()) throw Malformed("\"protocol\" is not an integer");
    if (protocol.get<std::int64_t>() != kProtocol) {
      throw Malformed("speaks protocol " + protocol.dump() + "; this ipem speaks protocol " +
                      std::to_string(kProtocol));
    }
    effectors_ = get_unsigned(*hello, "effectors");
    if (effectors_ == 0) throw Malformed("\"effectors\" must be at least 1");
    std::optional<Time> fallback;
    if (hello->contains("default_timeout")) fallback = get_time(*hello, "default_timeout");
    timeouts_.assign(task_.domain.actions.size(), fallback.value_or(-1));
    if (hello->contains("timeouts")) {
      const json& declared = (*hello)["timeouts"];
      if (!declared.is_object()) throw Malformed("\"timeouts\" is not an object");
      for (const auto& [name, value] : declared.items()) {
        const std::optional<bb::ActionId> action = names_.action(name);
        if (!action) {
          warn("hello: \"timeouts\" names unknown action \"" + name + "\"; ignored");
          continue;
        }
        if (!value.is_number() || !std::isfinite(value.get<double>())) {
          throw Malformed("the time-out of \"" + name + "\" is not a finite number");
        }
        timeouts_[*action] = value.get<double>();
      }
    }
    for (bb::ActionId i = 0; i < timeouts_.size(); ++i) {
      if (timeouts_[i] <= 0) {
        throw Malformed("no positive time-out for action \"" +
                        task_.domain.symbols.name(task_.domain.actions[i].name) +
                        "\" and no default_timeout");
      }
    }
    if (hello->contains("time")) now_ = get_time(*hello, "time");
    last_observed_ = now_;
    next_ = get_next(*hello, false, now_).value_or(std::nullopt);
  } catch (const Malformed& error) {
    throw std::runtime_error(at + error.what());
  }
}

std::size_t ProcessEffector::free_effectors() const {
  if (failure_ || running_.size() >= effectors_) return 0;
  return effectors_ - running_.size();
}

Time ProcessEffector::timeout(bb::ActionId action) const {
  if (action >= timeouts_.size()) {
    throw std::invalid_argument("timeout: unknown action " + std::to_string(action));
  }
  return timeouts_[action];
}

std::optional<Time> ProcessEffector::next_event_time() const {
  if (failure_) return std::nullopt;
  return next_;
}

StartResult ProcessEffector::start(const GroundAction& action) {
  StartResult result;
  auto refuse = [&result](StartStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    return result;
  };
  if (failure_) return refuse(StartStatus::kNoFreeEffector, "the world failed: " + *failure_);
  // Only what cannot be named on the wire is refused here; the world judges
  // everything else.
  if (action.action >= task_.domain.actions.size()) {
    return refuse(StartStatus::kUnknownAction, "no action " + std::to_string(action.action));
  }
  const bb::ActionSchema& schema = task_.domain.actions[action.action];
  const std::string name = task_.domain.symbols.name(schema.name);
  nlohmann::ordered_json args = nlohmann::ordered_json::array();
  for (const std::optional<bb::ObjectId>& arg : action.args) {
    if (arg && *arg >= task_.problem.objects.size()) {
      return refuse(StartStatus::kBadArguments,
                    "(" + name + "): no object " + std::to_string(*arg));
    }
    args.push_back(
        arg ? nlohmann::ordered_json(task_.domain.symbols.name(task_.problem.objects[*arg].name))
            : nlohmann::ordered_json(nullptr));
  }
  const ExecutionId execution = next_execution_;
  const std::string what = "the start of execution " + std::to_string(execution);
  nlohmann::ordered_json request = {
      {"type", "start"}, {"execution", execution}, {"action", name}, {"args", args}};
  if (!send(request, what)) return refuse(StartStatus::kNoFreeEffector, *failure_);
  const Deadline deadline = deadline_after(options_.response_timeout);
  while (auto message = read_message(deadline, what)) {
    const std::string type = (*message)["type"].get<std::string>();
    if (type != "started" && type != "refused") {
      unexpected(type, what);
      continue;
    }
    try {
      const ExecutionId answered = get_unsigned(*message, "execution");
      if (answered != execution) {
        throw Malformed("answers execution " + std::to_string(answered) + ", not " +
                        std::to_string(execution));
      }
      if (type == "started") {
        const std::uint64_t effector = get_unsigned(*message, "effector");
        if (effector >= effectors_) {
          throw Malformed("effector " + std::to_string(effector) + " of " +
                          std::to_string(effectors_));
        }
        auto next = get_next(*message, false, now_);
        if (next) next_ = *next;
        running_[execution] = Running{static_cast<std::size_t>(effector), action.action};
        ++next_execution_;
        result.execution = execution;
        result.effector = static_cast<std::size_t>(effector);
        return result;
      }
      const std::string status = get_string(*message, "status", "");
      const std::string reason = get_string(*message, "message", "refused by the world");
      if (status == "no-free-effector") return refuse(StartStatus::kNoFreeEffector, reason);
      if (status == "unknown-action") return refuse(StartStatus::kUnknownAction, reason);
      if (status == "bad-arguments") return refuse(StartStatus::kBadArguments, reason);
      throw Malformed("unknown refusal status \"" + status + "\"");
    } catch (const Malformed& error) {
      warn(type + ": " + error.what() + "; skipped");
    }
  }
  return refuse(StartStatus::kNoFreeEffector, *failure_);
}

bool ProcessEffector::cancel(ExecutionId execution) {
  if (failure_ || !running_.contains(execution)) return false;
  const std::string what = "the cancel of execution " + std::to_string(execution);
  if (!send({{"type", "cancel"}, {"execution", execution}}, what)) return false;
  const Deadline deadline = deadline_after(options_.response_timeout);
  while (auto message = read_message(deadline, what)) {
    const std::string type = (*message)["type"].get<std::string>();
    if (type != "cancelled") {
      unexpected(type, what);
      continue;
    }
    try {
      const ExecutionId answered = get_unsigned(*message, "execution");
      if (answered != execution) {
        throw Malformed("answers execution " + std::to_string(answered) + ", not " +
                        std::to_string(execution));
      }
      const json& running = required(*message, "running");
      if (!running.is_boolean()) throw Malformed("\"running\" is not a boolean");
      auto next = get_next(*message, false, now_);
      if (next) next_ = *next;
      running_.erase(execution);
      return running.get<bool>();
    } catch (const Malformed& error) {
      warn(type + ": " + error.what() + "; skipped");
    }
  }
  return false;
}

std::vector<Observation> ProcessEffector::advance_until(Time until) {
  if (!std::isfinite(until) || until < now_) {
    throw std::invalid_argument("advance_until: " + number(until) +
                                " is not a finite time at or after now (" + number(now_) + ")");
  }
  std::vector<Observation> observed;
  if (failure_) return observed;
  const std::string what = "the advance until " + number(until);
  if (!send({{"type", "advance"}, {"until", until}}, what)) return observed;
  Deadline deadline = deadline_after(options_.response_timeout);
  while (auto message = read_message(deadline, what)) {
    const std::string type = (*message)["type"].get<std::string>();
    try {
      if (type == "now") {
        const Time time = get_time(*message, "time");
        if (time != until) {
          throw Malformed("time " + number(time) + " does not answer an advance until " +
                          number(until));
        }
        next_ = *get_next(*message, true, until);
        now_ = until;
        last_observed_ = until;
        return observed;
      }
      if (type == "added" || type == "deleted" || type == "sensed" || type == "finished" ||
          type == "failed") {
        Observation observation = parse_observation(*message, until);
        last_observed_ = observation.time;
        if (observation.kind == Observation::Kind::kFinished ||
            observation.kind == Observation::Kind::kFailed) {
          running_.erase(*observation.execution);
        }
        observed.push_back(std::move(observation));
        deadline = deadline_after(options_.response_timeout);
        continue;
      }
      unexpected(type, what);
    } catch (const Malformed& error) {
      warn(type + ": " + error.what() + "; skipped");
    }
  }
  // The world failed part-way: what it reported stands, and the clock is
  // where its last report left it. Except after a flood: then the answer is
  // the flood, and none of it is believed.
  if (flooded_) {
    observed.clear();
    last_observed_ = now_;
  }
  now_ = std::max(now_, last_observed_);
  return observed;
}

Observation ProcessEffector::parse_observation(const json& message, Time until) const {
  const std::string& type = message["type"].get_ref<const std::string&>();
  Observation observation;
  observation.time = get_time(message, "time");
  const Time floor = std::max(now_, last_observed_);
  if (observation.time < floor) {
    throw Malformed("time " + number(observation.time) + " goes backwards (after " + number(floor) +
                    ")");
  }
  if (observation.time > until) {
    throw Malformed("time " + number(observation.time) + " is after the advance's until " +
                    number(until));
  }
  auto execution = message.find("execution");
  if (execution != message.end() && !execution->is_null()) {
    observation.execution = get_unsigned(message, "execution");
  }
  if (type == "added" || type == "deleted") {
    observation.kind =
        type == "added" ? Observation::Kind::kFactAdded : Observation::Kind::kFactDeleted;
    if (observation.execution &&
        (*observation.execution == 0 || *observation.execution >= next_execution_)) {
      throw Malformed("execution " + std::to_string(*observation.execution) + " was never started");
    }
    observation.fact = names_.fact(required(message, "fact"));
    return observation;
  }
  if (!observation.execution) throw Malformed("no \"execution\"");
  auto running = running_.find(*observation.execution);
  if (running == running_.end()) {
    throw Malformed("execution " + std::to_string(*observation.execution) + " is not running");
  }
  if (type == "sensed") {
    observation.kind = Observation::Kind::kSensed;
    const json& args = required(message, "args");
    const bb::ActionSchema& schema = task_.domain.actions[running->second.action];
    if (!args.is_array() || args.size() != schema.parameters.size()) {
      throw Malformed("\"args\" is not an array of the " +
                      std::to_string(schema.parameters.size()) + " arguments of (" +
                      task_.domain.symbols.name(schema.name) + ")");
    }
    for (const json& arg : args) observation.bindings.push_back(names_.object(arg));
  } else {
    observation.kind =
        type == "finished" ? Observation::Kind::kFinished : Observation::Kind::kFailed;
    if (type == "failed") observation.reason = get_string(message, "reason", "");
  }
  return observation;
}

bool ProcessEffector::over_line_limit(const std::string& awaiting) {
  if (++answer_lines_ <= options_.max_answer_lines) return false;
  flooded_ = true;
  fail("flooded its output: more than " + std::to_string(options_.max_answer_lines) +
       " lines while waiting for " + awaiting);
  return true;
}

std::optional<std::string> ProcessEffector::read_line(Deadline deadline,
                                                      const std::string& awaiting) {
  awaiting_ = &awaiting;
  while (!failure_) {
    ProcessChannel::ReadResult read = channel_.read_line(deadline);
    switch (read.status) {
      case ProcessChannel::ReadStatus::kLine:
        if (over_line_limit(awaiting)) break;
        return std::move(read.line);
      case ProcessChannel::ReadStatus::kOversized:
        if (over_line_limit(awaiting)) break;
        warn("a line of " + std::to_string(read.oversized_bytes) + " bytes, over the limit of " +
             std::to_string(options_.max_line_bytes) + "; skipped");
        break;
      case ProcessChannel::ReadStatus::kTimedOut: {
        // effectors_ is 0 until the hello has been read.
        const double waited = effectors_ == 0 ? options_.hello_timeout : options_.response_timeout;
        fail("no answer to " + awaiting + " within " + number(waited) + " s");
        break;
      }
      case ProcessChannel::ReadStatus::kClosed:
        fail(ending("closed its stdout") + " while waiting for " + awaiting);
        break;
    }
  }
  return std::nullopt;
}

std::optional<json> ProcessEffector::read_message(Deadline deadline, const std::string& awaiting) {
  while (auto line = read_line(deadline, awaiting)) {
    json message = json::parse(*line, nullptr, false);
    if (message.is_discarded()) {
      warn("not JSON; skipped");
    } else if (!message.is_object()) {
      warn("not a JSON object; skipped");
    } else if (!message.contains("type") || !message["type"].is_string()) {
      warn("no \"type\" string; skipped");
    } else if (!wire::known_message_type(message["type"].get_ref<const std::string&>())) {
      warn("unknown type \"" + message["type"].get<std::string>() + "\"; skipped");
    } else {
      return message;
    }
  }
  return std::nullopt;
}

bool ProcessEffector::send(const nlohmann::ordered_json& message, const std::string& what) {
  if (failure_) return false;
  const std::string line = message.dump(-1, ' ', false, json::error_handler_t::replace);
  const int error = channel_.write_line(line, deadline_after(options_.response_timeout));
  answer_lines_ = answer_unusable_ = 0;  // a new request, a new answer to count
  if (error == 0) return true;
  if (error == ETIMEDOUT) {
    fail("did not read " + what + " within " + number(options_.response_timeout) + " s");
  } else if (error == EPIPE) {
    fail(ending("closed its stdin") + " before reading " + what);
  } else {
    fail("cannot write " + what + ": " + strerror(error));
  }
  return false;
}

void ProcessEffector::unexpected(const std::string& type, const std::string& awaiting) {
  warn("a \"" + type + "\" line while waiting for " + awaiting + "; skipped");
}

std::string ProcessEffector::where() const {
  return channel_.program() + ": line " + std::to_string(channel_.lines_read());
}

void ProcessEffector::warn(const std::string& reason) {
  // Kept and logged up to a bound, counted always: a program that babbles
  // must not fill the memory or the log.
  ++warning_count_;
  const auto logger = spdlog::get("ipem");
  if (warnings_.size() < options_.max_kept_warnings) {
    warnings_.push_back(where() + ": " + reason);
    if (logger) logger->warn("{}", warnings_.back());
  } else if (warning_count_ == options_.max_kept_warnings + 1 && logger) {
    logger->warn("{}: more warnings; they are counted, no longer shown", channel_.program());
  }
  if (++answer_unusable_ > options_.max_unusable_lines && !failure_)
    fail("babbles: more than " + std::to_string(options_.max_unusable_lines) +
         " unusable lines while waiting for " +
         (awaiting_ ? *awaiting_ : std::string("its hello")));
}

void ProcessEffector::fail(const std::string& reason) {
  failure_ = channel_.program() + ": " + reason + " (after line " +
             std::to_string(channel_.lines_read()) + " of its output)";
  if (auto logger = spdlog::get("ipem")) logger->error("{}", *failure_);
  channel_.kill();
}

std::string ProcessEffector::ending(const std::string& otherwise) {
  // A program that closes its output is usually exiting: give it a moment
  // so the message can say how it ended.
  return channel_.wait_for_exit(deadline_after(options_.exit_grace)).value_or(otherwise);
}

}  // namespace ipem::sim

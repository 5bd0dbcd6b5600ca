#pragma once
// The plumbing under ProcessEffector: one child program, spawned without a
// shell, and the two pipes to its stdin and stdout, read and written as
// lines. It knows nothing of the protocol spoken over them; it exists so that
// process_effector.cc can be about messages, and so that everything that can
// block or kill the host (poll, write, SIGPIPE, waitpid) sits in one place.
//
// What it owns: the child's process id until the child is reaped, both pipe
// ends (non-blocking, close-on-exec, kept above stdin, stdout and stderr),
// and the output read but not yet handed out as lines. The child's stderr is
// left as the host's. The child runs in a process group of its own, so that
// ending it ends what it started too (a wrapper script's program, a helper
// it forked); the price is that a terminal's Ctrl-C reaches only the host,
// and a child that outlives a killed host ends when it sees its stdin close.
//
// How it reports trouble:
// - Starting: the constructor throws std::runtime_error "cannot start
//   'PROGRAM': reason" (a pipe cannot be made, the program is missing or not
//   executable); nothing is left behind.
// - Reading: read_line never throws; it returns a status (a line, a line
//   dropped for its size, the deadline passed, the output ended).
// - Writing: write_line never throws; it returns 0 or an errno.
// - Neither ever blocks past its deadline, and a child that dies while being
//   written to is an EPIPE, never a SIGPIPE death of the host.
// Deciding what any of it means (warn, fail, retry) is the caller's job.
//
// Not thread-safe; not copyable or movable (it owns a process).

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ipem::sim {

class ProcessChannel {
 public:
  using Clock = std::chrono::steady_clock;
  using Deadline = Clock::time_point;

  // `seconds` of wall clock from now.
  static Deadline deadline_after(double seconds);

  // What read_line found.
  enum class ReadStatus {
    kLine,       // `line` holds the next line, without its "\n" or "\r\n"
    kOversized,  // a line longer than max_line_bytes was dropped whole
    kTimedOut,   // no complete line by the deadline; call again to go on
    kClosed,     // the child closed its stdout, reading it failed, or kill() was called
  };
  struct ReadResult {
    ReadStatus status = ReadStatus::kClosed;
    std::string line;                 // kLine only
    std::size_t oversized_bytes = 0;  // kOversized only: the dropped line's length
  };

  // Spawns `command` (command[0] is looked up on PATH) with its stdin and
  // stdout on our pipes, no blocked signals and SIGPIPE at its default,
  // whatever the host did to its own. Lines of output longer than
  // `max_line_bytes` are dropped (see read_line). Throws
  // std::invalid_argument for an empty command and std::runtime_error as
  // described above.
  ProcessChannel(std::vector<std::string> command, std::size_t max_line_bytes);
  // kill().
  ~ProcessChannel();
  ProcessChannel(const ProcessChannel&) = delete;
  ProcessChannel& operator=(const ProcessChannel&) = delete;

  // command[0], for messages.
  const std::string& program() const { return command_[0]; }
  // The child's process id until it is reaped; -1 after.
  pid_t pid() const { return pid_; }
  // Lines of output handed out so far, oversized ones included: the number
  // of the last line read_line returned or dropped.
  std::size_t lines_read() const { return lines_read_; }

  // The next line of the child's output, waiting for it until `deadline`.
  // A line over the size limit is counted and reported as kOversized once
  // its newline arrives; memory stays bounded meanwhile, since its bytes are
  // dropped as they come. kClosed is final: whatever partial line was
  // buffered is lost.
  ReadResult read_line(Deadline deadline);
  // Writes `line` and a "\n" to the child's stdin by `deadline`. Returns 0,
  // or an errno: ETIMEDOUT when the child stopped reading, EPIPE when it
  // closed its stdin (or exited), EBADF after close_input() or kill(), or
  // whatever else write(2) reported. The host's SIGPIPE disposition and
  // signal mask are left as they were.
  int write_line(std::string_view line, Deadline deadline);
  // Closes the child's stdin, so that it sees EOF; idempotent.
  void close_input();
  // Reaps the child if it exits by `deadline` (checking every 2 ms, at least
  // once), kills what is left of its process group, and says how it ended:
  // "exited with status 3", "was killed by signal 9 (Killed)". None when it
  // still runs at the deadline or has been reaped already.
  std::optional<std::string> wait_for_exit(Deadline deadline);
  // Closes both pipes, kills the child and its process group with SIGKILL
  // and reaps the child; idempotent.
  void kill();

 private:
  std::vector<std::string> command_;
  std::size_t max_line_bytes_;
  pid_t pid_ = -1;
  int to_child_ = -1;          // the child's stdin
  int from_child_ = -1;        // the child's stdout
  std::string buffer_;         // output read but not yet split into lines
  bool discarding_ = false;    // inside an oversized line, dropping up to its newline
  std::size_t discarded_ = 0;  // bytes of that line dropped so far
  std::size_t lines_read_ = 0;
};

}  // namespace ipem::sim

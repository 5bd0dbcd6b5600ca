#include "sim/process_channel.h"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <utility>

extern char** environ;

namespace ipem::sim {

namespace {

using Clock = ProcessChannel::Clock;

// Rounded up, so poll never spins on a deadline less than a millisecond off.
int milliseconds_until(Clock::time_point deadline) {
  auto left = deadline - Clock::now();
  if (left <= Clock::duration::zero()) return 0;
  auto ms = std::chrono::ceil<std::chrono::milliseconds>(left).count();
  return static_cast<int>(std::min<long long>(ms, 1 << 30));
}

std::string status_text(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  return "ended";
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// Moves a pipe end above stdin, stdout and stderr: a host started with one
// of them closed gets it back from pipe2, and the child's dup2 onto 0 and 1
// would then clobber or keep the wrong end.
void above_standard_streams(int& fd) {
  if (fd > STDERR_FILENO) return;
  const int moved = fcntl(fd, F_DUPFD_CLOEXEC, STDERR_FILENO + 1);
  if (moved < 0) return;  // the spawn then reports what goes wrong
  ::close(fd);
  fd = moved;
}

// Writes all of `data` to the non-blocking `fd` by `deadline`; 0 or an
// errno (ETIMEDOUT when the reader stopped reading). SIGPIPE is blocked for
// this thread around the write and a SIGPIPE the write raised is consumed,
// so a reader that died is an EPIPE, never the death of the host, and the
// host's own SIGPIPE disposition is left alone.
int write_all(int fd, std::string_view data, Clock::time_point deadline) {
  sigset_t pipe_signal;
  sigset_t old_mask;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old_mask);
  sigset_t pending;
  sigpending(&pending);
  const bool already_pending = sigismember(&pending, SIGPIPE) == 1;
  int error = 0;
  while (!data.empty()) {
    ssize_t written = ::write(fd, data.data(), data.size());
    if (written >= 0) {
      data.remove_prefix(static_cast<std::size_t>(written));
      continue;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      error = errno;
      break;
    }
    pollfd writable{fd, POLLOUT, 0};
    if (::poll(&writable, 1, milliseconds_until(deadline)) == 0) {
      error = ETIMEDOUT;
      break;
    }
  }
  if (error == EPIPE && !already_pending) {
    const timespec no_wait{0, 0};
    while (sigtimedwait(&pipe_signal, nullptr, &no_wait) < 0 && errno == EINTR) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  return error;
}

}  // namespace

ProcessChannel::Deadline ProcessChannel::deadline_after(double seconds) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

ProcessChannel::ProcessChannel(std::vector<std::string> command, std::size_t max_line_bytes)
    : command_(std::move(command)), max_line_bytes_(max_line_bytes) {
  if (command_.empty() || command_[0].empty()) {
    throw std::invalid_argument("ProcessChannel: empty command");
  }
  int to[2];    // ipem -> the program's stdin
  int from[2];  // the program's stdout -> ipem
  if (pipe2(to, O_CLOEXEC) != 0) {
    throw std::runtime_error("cannot start '" + command_[0] + "': pipe: " + strerror(errno));
  }
  if (pipe2(from, O_CLOEXEC) != 0) {
    const int error = errno;
    ::close(to[0]);
    ::close(to[1]);
    throw std::runtime_error("cannot start '" + command_[0] + "': pipe: " + strerror(error));
  }
  for (int* end : {&to[0], &to[1], &from[0], &from[1]}) above_standard_streams(*end);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_adddup2(&files, to[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&files, from[1], STDOUT_FILENO);
  // The child starts with no blocked signals and SIGPIPE at its default,
  // whatever the host did to its own.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t no_signals;
  sigemptyset(&no_signals);
  posix_spawnattr_setsigmask(&attributes, &no_signals);
  sigset_t pipe_signal;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  posix_spawnattr_setsigdefault(&attributes, &pipe_signal);
  // A process group of its own (its id is the child's): kill() then ends
  // whatever the program started too, a wrapper script's children included.
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes,
                           POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
  std::vector<char*> argv;
  for (std::string& argument : command_) argv.push_back(argument.data());
  argv.push_back(nullptr);
  const int spawned =
      posix_spawnp(&pid_, command_[0].c_str(), &files, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&files);
  ::close(to[0]);
  ::close(from[1]);
  to_child_ = to[1];
  from_child_ = from[0];
  if (spawned != 0) {
    pid_ = -1;
    close_fd(to_child_);
    close_fd(from_child_);
    throw std::runtime_error("cannot start '" + command_[0] + "': " + strerror(spawned));
  }
  fcntl(to_child_, F_SETFL, fcntl(to_child_, F_GETFL) | O_NONBLOCK);
  fcntl(from_child_, F_SETFL, fcntl(from_child_, F_GETFL) | O_NONBLOCK);
}

ProcessChannel::~ProcessChannel() { kill(); }

ProcessChannel::ReadResult ProcessChannel::read_line(Deadline deadline) {
  while (from_child_ >= 0) {
    const std::size_t newline = buffer_.find('\n');
    if (newline != std::string::npos) {
      ++lines_read_;
      const bool oversized = discarding_ || newline > max_line_bytes_;
      const std::size_t length = discarded_ + newline;
      std::string line = buffer_.substr(0, oversized ? 0 : newline);
      buffer_.erase(0, newline + 1);
      discarding_ = false;
      discarded_ = 0;
      if (oversized) return {ReadStatus::kOversized, {}, length};
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return {ReadStatus::kLine, std::move(line), 0};
    }
    if (buffer_.size() > max_line_bytes_) {  // keep memory bounded
      discarding_ = true;
      discarded_ += buffer_.size();
      buffer_.clear();
    }
    pollfd readable{from_child_, POLLIN, 0};
    const int ready = ::poll(&readable, 1, milliseconds_until(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) return {ReadStatus::kTimedOut, {}, 0};
    char chunk[1 << 16];
    const ssize_t got = ::read(from_child_, chunk, sizeof chunk);
    if (got > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(got));
    } else if (got == 0 || (errno != EINTR && errno != EAGAIN && errno != EWOULDBLOCK)) {
      break;
    }
  }
  return {ReadStatus::kClosed, {}, 0};
}

int ProcessChannel::write_line(std::string_view line, Deadline deadline) {
  std::string data;
  data.reserve(line.size() + 1);
  data.append(line);
  data.push_back('\n');
  return write_all(to_child_, data, deadline);
}

void ProcessChannel::close_input() { close_fd(to_child_); }

std::optional<std::string> ProcessChannel::wait_for_exit(Deadline deadline) {
  while (pid_ > 0) {
    // Seen ended but not yet reaped, the child keeps its id, so the group
    // killed next is still its own; what it started may run there yet.
    siginfo_t ended{};
    if (waitid(P_PID, static_cast<id_t>(pid_), &ended, WEXITED | WNOHANG | WNOWAIT) == 0 &&
        ended.si_pid == pid_) {
      ::kill(-pid_, SIGKILL);
      int status = 0;
      while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
      pid_ = -1;
      return status_text(status);
    }
    if (Clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return std::nullopt;
}

void ProcessChannel::kill() {
  close_fd(to_child_);
  if (pid_ > 0) {
    // The whole group: the program and anything it started that stayed in
    // it. The group outlives the program only while one of them lives.
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
  }
  close_fd(from_child_);
}

}  // namespace ipem::sim

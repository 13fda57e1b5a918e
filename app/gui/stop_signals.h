#pragma once
/// SIGINT and SIGTERM for the GUI (#16): a Ctrl-C in the terminal or a system shutdown ends a
/// running session as Stop does. The handler only writes the signal's number into a self-pipe
/// (write() is async-signal-safe; no Qt call happens in it); a QSocketNotifier on the pipe's other
/// end calls `on_signal` on the GUI thread. The previous handlers come back at destruction.
/// One instance per process, GUI thread only. Throws std::system_error when the pipe cannot be
/// made, std::logic_error for a second instance.

#include <csignal>
#include <functional>
#include <memory>

class QSocketNotifier;

namespace hybridarm::app {

class StopSignals {
 public:
  explicit StopSignals(std::function<void(int signal_number)> on_signal);
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  ~StopSignals();

 private:
  void drain();

  std::function<void(int)> on_signal_;
  int read_fd_ = -1;
  int write_fd_ = -1;
  std::unique_ptr<QSocketNotifier> notifier_;
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace hybridarm::app

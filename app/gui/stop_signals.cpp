#include "app/gui/stop_signals.h"

#include <fcntl.h>
#include <unistd.h>

#include <QSocketNotifier>

#include <atomic>
#include <cerrno>
#include <stdexcept>
#include <system_error>

namespace hybridarm::app {
namespace {

// The handler's only state: the pipe's write end, set before the handlers are installed.
std::atomic<int> g_write_fd{-1};

extern "C" void onStopSignal(int signal_number) {
  const int saved_errno = errno;
  const auto byte = static_cast<unsigned char>(signal_number);
  // A full pipe (signals far faster than the GUI reads them) loses a byte: one is enough.
  [[maybe_unused]] const ssize_t n = ::write(g_write_fd.load(), &byte, 1);
  errno = saved_errno;
}

}  // namespace

StopSignals::StopSignals(std::function<void(int)> on_signal) : on_signal_(std::move(on_signal)) {
  if (g_write_fd.load() != -1) throw std::logic_error("StopSignals: one instance per process");
  int fds[2] = {-1, -1};
  if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0)
    throw std::system_error(errno, std::generic_category(), "StopSignals: pipe2");
  read_fd_ = fds[0];
  write_fd_ = fds[1];
  g_write_fd.store(write_fd_);
  notifier_ = std::make_unique<QSocketNotifier>(read_fd_, QSocketNotifier::Read);
  QObject::connect(notifier_.get(), &QSocketNotifier::activated, notifier_.get(),
                   [this] { drain(); });
  struct sigaction a {};
  a.sa_handler = onStopSignal;
  a.sa_flags = SA_RESTART;  // the GUI's own reads and writes are not interrupted
  sigemptyset(&a.sa_mask);
  sigaction(SIGINT, &a, &old_int_);
  sigaction(SIGTERM, &a, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  notifier_.reset();
  g_write_fd.store(-1);
  ::close(write_fd_);
  ::close(read_fd_);
}

void StopSignals::drain() {
  unsigned char buffer[16];
  int last = 0;
  ssize_t n = 0;
  while ((n = ::read(read_fd_, buffer, sizeof buffer)) > 0) last = buffer[n - 1];
  if (last != 0) on_signal_(last);
}

}  // namespace hybridarm::app

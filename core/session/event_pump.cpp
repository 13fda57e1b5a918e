#include "core/session/event_pump.h"

#include <array>
#include <chrono>

#include "core/safety/fault_code.h"
#include "core/store/session_recording.h"

namespace hybridarm::core {
namespace {

// A fault's black box freezes 0.5 s after the fault; events are rare. 10 ms keeps the record and
// the UI's view current without spinning.
constexpr std::chrono::milliseconds kPollInterval{10};

}  // namespace

SessionEventPump::SessionEventPump(SpscRing<SupervisorEvent>* events, BlackBox* box,
                                   SessionRecording* recording, double period_s,
                                   std::size_t forward_capacity)
    : events_(events),
      box_(box),
      recording_(recording),
      period_s_(period_s),
      forward_capacity_(forward_capacity) {}

SessionEventPump::~SessionEventPump() { stop(); }

void SessionEventPump::start() {
  if (thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = false;
  }
  thread_ = std::thread([this] { threadMain(); });
}

void SessionEventPump::stop() noexcept {
  if (thread_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  drainOnce();
}

void SessionEventPump::flush() {
  if (!thread_.joinable()) {
    drainOnce();
    return;
  }
  std::unique_lock lock(mutex_);
  const std::uint64_t ticket = ++flush_requested_;
  wake_.notify_all();
  flushed_cv_.wait(lock, [&] { return flush_done_ >= ticket || stop_; });
}

void SessionEventPump::threadMain() noexcept {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, kPollInterval, [&] { return stop_ || flush_requested_ > flush_done_; });
    const std::uint64_t ticket = flush_requested_;
    lock.unlock();
    drainOnce();
    lock.lock();
    flush_done_ = ticket;
    flushed_cv_.notify_all();
  }
}

void SessionEventPump::drainOnce() noexcept {
  if (events_ == nullptr) return;
  try {
    std::array<SupervisorEvent, 64> batch{};
    for (std::size_t n = events_->popBatch(batch); n > 0; n = events_->popBatch(batch)) {
      for (std::size_t i = 0; i < n; ++i) handle(batch[i]);
    }
    if (recording_ != nullptr && box_ != nullptr) recording_->pollBlackBox(*box_);
  } catch (...) {
    // Out of memory while copying a black box: the events stay counted; the next round retries.
  }
}

void SessionEventPump::handle(const SupervisorEvent& e) {
  if (recording_ != nullptr) {
    const auto t_ns = static_cast<std::int64_t>(static_cast<double>(e.cycle) * period_s_ * 1e9);
    recording_->supervisorEvent(e, t_ns);
  }
  std::lock_guard lock(mutex_);
  ++summary_.events;
  if (e.kind == SupervisorEventKind::kStateChanged) summary_.state = e.to;
  if (e.kind == SupervisorEventKind::kFaultLatched && ++summary_.faults == 1) {
    summary_.first_fault =
        std::string(technicalName(e.fault)) + ": " + std::string(clinicianMessage(e.fault));
  }
  if (forward_capacity_ == 0) return;
  if (forwarded_.size() >= forward_capacity_) {
    forwarded_.pop_front();
    ++summary_.forwarded_dropped;
  }
  forwarded_.push_back(e);
}

std::size_t SessionEventPump::take(std::span<SupervisorEvent> out) {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  while (n < out.size() && !forwarded_.empty()) {
    out[n++] = forwarded_.front();
    forwarded_.pop_front();
  }
  return n;
}

SessionEventSummary SessionEventPump::summary() const {
  std::lock_guard lock(mutex_);
  return summary_;
}

}  // namespace hybridarm::core

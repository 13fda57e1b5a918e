#include "ui/facade_adapter.h"

namespace hybridarm::ui {

FacadeAdapter::FacadeAdapter(QObject* parent, int drain_interval_ms, int status_interval_ms)
    : QObject(parent), batch_(4096) {
  drain_timer_.setInterval(drain_interval_ms);
  drain_timer_.setTimerType(Qt::PreciseTimer);
  status_timer_.setInterval(status_interval_ms);
  connect(&drain_timer_, &QTimer::timeout, this, &FacadeAdapter::drain);
  connect(&status_timer_, &QTimer::timeout, this, &FacadeAdapter::publishStatus);
}

void FacadeAdapter::attach(core::TherapySession* session) {
  session_ = session;
  core::ControlFacade* facade = session != nullptr ? &session->facade() : nullptr;
  facade_.store(facade, std::memory_order_release);
  drained_ = 0;
  last_loop_time_ns_ = 0;
  rate_hz_ = 0.0;
  rate_cycles_ = 0;
  status_ = {};
  state_ = core::SupervisorState::kDisabled;
  fault_ = core::FaultCode::kNone;
  if (facade == nullptr) {
    drain_timer_.stop();
    status_timer_.stop();
    return;
  }
  rate_clock_.start();
  drain_timer_.start();
  status_timer_.start();
}

void FacadeAdapter::emergencyStop() noexcept {
  if (core::ControlFacade* f = facade_.load(std::memory_order_acquire)) f->emergencyStop();
}

void FacadeAdapter::drainNow() { drain(); }

void FacadeAdapter::drain() {
  core::ControlFacade* f = facade();
  if (f == nullptr) return;
  // Everything queued moves in whole batches; one telemetry() signal per batch keeps the
  // receivers' per-call overhead off the 1 kHz path.
  for (;;) {
    const std::size_t n = f->drainTelemetry(batch_);
    if (n == 0) break;
    drained_ += n;
    const core::TelemetrySample& newest = batch_[n - 1];
    last_loop_time_ns_ = newest.loop_time_ns;
    Q_EMIT telemetry(std::span<const core::TelemetrySample>(batch_.data(), n));
    const auto state = newest.outputs.supervisor_state;
    const auto fault = newest.outputs.fault;
    if (state != state_ || fault != fault_) {
      state_ = state;
      fault_ = fault;
      Q_EMIT supervisorStateChanged(state, fault);
    }
    if (n < batch_.size()) break;
  }
  for (;;) {
    const std::size_t n = session_->takeEvents(events_);
    for (std::size_t i = 0; i < n; ++i) Q_EMIT supervisorEvent(events_[i]);
    if (n < events_.size()) break;
  }
}

void FacadeAdapter::publishStatus() {
  core::ControlFacade* f = facade();
  if (f == nullptr) return;
  status_ = f->status();
  const qint64 elapsed_ms = rate_clock_.restart();
  const std::uint64_t cycles = status_.loop.cycles;
  if (elapsed_ms > 0 && cycles >= rate_cycles_) {
    rate_hz_ =
        static_cast<double>(cycles - rate_cycles_) * 1000.0 / static_cast<double>(elapsed_ms);
  }
  rate_cycles_ = cycles;
  Q_EMIT statusUpdated(status_, rate_hz_);
}

}  // namespace hybridarm::ui

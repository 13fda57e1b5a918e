#pragma once
/// The thin Qt adapter around an open session (core::TherapySession): a QTimer on the GUI thread
/// drains the loop's UI telemetry ring (through the session's ControlFacade) and the supervisor's
/// events the session has recorded, in batches, and hands them on as signals; every few hundred
/// milliseconds it publishes the facade's status with the measured control rate. It owns nothing
/// of the session: the session controller attaches the open session and detaches it before the
/// session goes.
/// Thread: GUI thread, except emergencyStop(), which is a single atomic store into the loop's
/// stop flag (through an atomic pointer) and may be called from any thread while a facade is
/// attached. No throw from the signals' emitters but what the slots throw.

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "core/control/control_facade.h"
#include "core/session/therapy_session.h"

namespace hybridarm::ui {

class FacadeAdapter : public QObject {
  Q_OBJECT

 public:
  /// Drains every `drain_interval_ms` (the UI ring holds 2 s: 20 ms leaves a wide margin) and
  /// publishes the status every `status_interval_ms`.
  explicit FacadeAdapter(QObject* parent = nullptr, int drain_interval_ms = 20,
                         int status_interval_ms = 250);

  /// Starts draining `session` (nullptr: stops); it must have a facade (not passive) and outlive
  /// the attachment.
  void attach(core::TherapySession* session);
  [[nodiscard]] core::ControlFacade* facade() const noexcept {
    return facade_.load(std::memory_order_acquire);
  }

  /// The e-stop: sets the loop's stop flag now, without a queue, a lock or the timer. The next
  /// cycle reads it first. No effect without a facade (then nothing is driven).
  void emergencyStop() noexcept;

  /// Drains at once (the session controller calls it before detaching).
  void drainNow();

  [[nodiscard]] const core::FacadeStatus& lastStatus() const noexcept { return status_; }
  /// Cycles per second of wall-clock time over the last status interval [Hz].
  [[nodiscard]] double controlRateHz() const noexcept { return rate_hz_; }
  /// The newest sample's loop time [ns] (the time axis of events and parameter changes).
  [[nodiscard]] std::int64_t lastLoopTimeNs() const noexcept { return last_loop_time_ns_; }
  [[nodiscard]] core::SupervisorState supervisorState() const noexcept { return state_; }
  [[nodiscard]] core::FaultCode fault() const noexcept { return fault_; }
  /// Samples drained since the last attach().
  [[nodiscard]] std::uint64_t samplesDrained() const noexcept { return drained_; }

 signals:
  /// A batch of telemetry, oldest first; valid only during the call.
  void telemetry(std::span<const hybridarm::core::TelemetrySample> batch);
  void supervisorEvent(const hybridarm::core::SupervisorEvent& event);
  /// The supervisor's state or latched fault changed in the telemetry.
  void supervisorStateChanged(hybridarm::core::SupervisorState state,
                              hybridarm::core::FaultCode fault);
  void statusUpdated(const hybridarm::core::FacadeStatus& status, double rate_hz);

 private:
  void drain();
  void publishStatus();

  core::TherapySession* session_ = nullptr;
  std::atomic<core::ControlFacade*> facade_{nullptr};
  QTimer drain_timer_;
  QTimer status_timer_;
  std::vector<core::TelemetrySample> batch_;
  std::array<core::SupervisorEvent, 64> events_{};
  core::FacadeStatus status_;
  QElapsedTimer rate_clock_;
  std::uint64_t rate_cycles_ = 0;
  double rate_hz_ = 0.0;
  std::int64_t last_loop_time_ns_ = 0;
  std::uint64_t drained_ = 0;
  core::SupervisorState state_ = core::SupervisorState::kDisabled;
  core::FaultCode fault_ = core::FaultCode::kNone;
};

}  // namespace hybridarm::ui

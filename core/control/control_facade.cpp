#include "core/control/control_facade.h"

namespace hybridarm::core {

ControlFacade::ControlFacade(Plant& plant, TherapyHandler& handler,
                             const ControlLoopOptions& options)
    : handler_(handler),
      loop_(plant, handler, options),
      period_s_(1.0 / options.rate_hz),
      last_config_(handler.controller().config()) {}

ControlFacade::~ControlFacade() { stopLoop(); }

void ControlFacade::startLoop() {
  if (!loop_.running()) loop_.start();
}

void ControlFacade::stopLoop() noexcept { loop_.stop(); }

HeadlessRunSummary ControlFacade::runHeadless(const HeadlessRunHooks& hooks) {
  return runLoopHeadless(loop_, hooks);
}

bool ControlFacade::post(TherapyCommand c) { return loop_.postCommand(therapyCommand(c)); }

bool ControlFacade::startTherapy() { return post(TherapyCommand::kStart); }

bool ControlFacade::stopTherapy() { return post(TherapyCommand::kStop); }

bool ControlFacade::resetFault() {
  loop_.clearEmergencyStop();
  return post(TherapyCommand::kReset);
}

std::optional<std::string> ControlFacade::checkConfig(const ControllerConfig& config) const {
  return handler_.checkConfig(config);
}

std::optional<std::string> ControlFacade::applyConfig(const ControllerConfig& config) {
  if (auto why = handler_.submitConfig(config)) return why;
  if (!post(TherapyCommand::kApplyConfig))
    return std::string("the control loop's command queue is full; try again");
  last_config_ = config;
  return std::nullopt;
}

std::size_t ControlFacade::drainTelemetry(std::span<TelemetrySample> out) noexcept {
  const std::size_t n = loop_.telemetry(TelemetryChannel::kUi).popBatch(out);
  handler_.renewOperatorLease();  // the operator's screen is alive, whether samples came or not
  if (n > 0) {
    last_sample_ = out[n - 1];
    have_sample_ = true;
  }
  return n;
}

FacadeStatus ControlFacade::status() const {
  FacadeStatus s;
  s.loop_running = loop_.running();
  s.loop = loop_.status();
  s.have_sample = have_sample_;
  s.supervisor_state = last_sample_.outputs.supervisor_state;
  s.fault = last_sample_.outputs.fault;
  s.active_limits = last_sample_.outputs.active_limits;
  s.emergency_stop_latched = last_sample_.emergency_stop;
  s.last_cycle = last_sample_.cycle;
  return s;
}

}  // namespace hybridarm::core

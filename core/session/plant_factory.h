#pragma once
/// How a session gets its exoskeleton without core knowing what it is: the application gives
/// TherapySession a PlantFactory (app/session/device_plant_factory.h: the simulation, the emulated
/// CAN bus, the real CAN bus), which opens a SessionPlant for the request. The factory applies
/// the request's simulated patient and start; the session builds the handler, the loop and the
/// record around the plant. Thread: the session's owner thread. open() throws std::exception whose
/// what() a therapist can act on.

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/plant/plant.h"
#include "core/session/session_request.h"

namespace hybridarm::core {

/// What a plant has to say when its session ends (the CAN log's frame counts, a write error).
struct PlantReport {
  std::vector<std::string> lines;   ///< for the CLI's summary and the record's notes
  std::vector<std::string> errors;  ///< something was lost; also printed on stderr by the CLI
};

/// An open exoskeleton for one session. Destroying it closes the device.
class SessionPlant {
 public:
  SessionPlant() = default;
  SessionPlant(const SessionPlant&) = delete;
  SessionPlant& operator=(const SessionPlant&) = delete;
  virtual ~SessionPlant() = default;

  /// The plant the control loop drives; its period is the profile's control period.
  [[nodiscard]] virtual Plant& plant() = 0;
  /// The index in the plant's frames of the profile's driven joint.
  [[nodiscard]] virtual std::size_t drivenJointIndex() const = 0;
  /// The plant's joints in telemetry order (the recorded channels' prefixes), from the profile.
  [[nodiscard]] virtual std::vector<std::string> jointNames() const = 0;
  /// Device-side parameters for the session record: an object with at least "kind" and "name"
  /// (and, for a simulation, what the simulated patient and the start resolved to).
  [[nodiscard]] virtual nlohmann::json parameters() const = 0;
  /// Notes for the record as the session begins (e.g. where the CAN capture goes).
  [[nodiscard]] virtual std::vector<std::string> startNotes() const { return {}; }
  /// After the loop has stopped: flushes what the plant keeps beside the loop (the CAN log).
  virtual PlantReport close() { return {}; }
};

class PlantFactory {
 public:
  PlantFactory() = default;
  PlantFactory(const PlantFactory&) = delete;
  PlantFactory& operator=(const PlantFactory&) = delete;
  virtual ~PlantFactory() = default;

  /// Opens request.device for the session (a simulation is set up with request.patient and
  /// request.start; a CAN bus is configured and started).
  [[nodiscard]] virtual std::unique_ptr<SessionPlant> open(const SessionRequest& request) = 0;
};

}  // namespace hybridarm::core

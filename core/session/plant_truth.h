#pragma once
/// The simulated plant's truth (PlantTruth, #20) applied to a device profile: the profile
/// the simulation integrates, while the controller keeps the one it was given. No Qt; not
/// real-time; the UI shows the arm it derives. Units SI: kg, m, kg m^2, N m, N m s/rad.

#include <nlohmann/json_fwd.hpp>

#include "core/profile/device_profile.h"
#include "core/session/session_request.h"

namespace hybridarm::core {

/// The patient's arm alone: the profile's exoskeleton_with_arm load (4.2) less its exoskeleton
/// (4.1). M = Mwa - Me; rho = (Mwa rhowa - Me rhoe) / M; J = Jwa - Je.
[[nodiscard]] LoadParams armOf(const JointProfile& joint);

/// The exoskeleton (4.1) and `arm` together: the masses add, the centres of mass average by mass,
/// the inertias about the same axis add.
[[nodiscard]] LoadParams withArm(const LoadParams& exoskeleton, const LoadParams& arm);

/// `profile` with its driven joint's exoskeleton_with_arm load and friction (11) replaced by the
/// truth's. The arm's centre of mass keeps its direction; an arm inertia not given scales with
/// m l^2 from the profile's arm. Throws std::invalid_argument naming the field for a value that
/// is not finite or outside its range (mass (0, 50] kg, distance (0, 1] m, inertia (0, 10] kg m^2,
/// friction [0, 50] N m and [0, 50] N m s/rad, scale [0, 10]).
[[nodiscard]] DeviceProfile plantTruthProfile(const DeviceProfile& profile,
                                              const PlantTruth& truth);

/// What the simulated plant ran with, for the session's record: the arm's mass, centre-of-mass
/// distance and inertia, the friction, and which of them the request changed.
[[nodiscard]] nlohmann::json plantTruthJson(const DeviceProfile& profile, const PlantTruth& truth);

}  // namespace hybridarm::core

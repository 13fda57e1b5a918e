#pragma once
/// HDF5 export of a session (docs/storage.md, "HDF5 export"), for researchers with h5py, MATLAB
/// (h5read) or any HDF5 reader. Layout:
///   /                      attributes: the session's metadata (format, session_id, patient_code,
///                          therapist, started_utc, ended_utc, end_reason, device, profile, mode,
///                          rate_hz, software_version, sample counts, profile_json,
///                          parameters_json, safety_limits_json, ...)
///   /channels/<name>       one 1-D dataset per channel (f8 as double, i8 as int64, u8 as uint64),
///                          attributes unit, description, dtype; /channels/loop_time is the time
///                          axis (ns, the control loop's clock)
///   /events                compound: t_ns, kind, code, has_code, text, actor, actor_name
///   /parameter_changes     compound: t_ns, name, old_value, new_value, actor, actor_name
/// Values are the stored words, bit-exact, in the store's units (as the CSV export). Pseudonymised
/// by the CSV export's rules: no patient name, therapist, actor names or note texts.
/// A new file gets mode 0600 whatever the umask (it is patient data); an existing one that others
/// may read keeps its mode and the result carries the warning.
/// Thread: the review's. Throws StoreError (kNotFound for an unknown session or channel, kIo when
/// the file cannot be created or written).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/store/session_review.h"

namespace hybridarm::core {

struct Hdf5ExportOptions {
  std::vector<std::string> channels;  ///< names as in channels.h; empty: every channel
  bool pseudonymize = false;
  TimeRange range;  ///< loop time
};

struct Hdf5ExportResult {
  std::uint64_t samples = 0;
  std::uint64_t events = 0;
  std::uint64_t parameter_changes = 0;
  std::string permission_warning;  ///< an existing file's wider mode (file_permissions.h), or ""
};

/// Writes session `session_id` to `file` as above.
Hdf5ExportResult exportSessionHdf5(SessionReview& review, std::int64_t session_id,
                                   const Hdf5ExportOptions& options,
                                   const std::filesystem::path& file);

}  // namespace hybridarm::core

#pragma once
/// What the database holds about a session, read through its own read-only connection.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/store/store_types.h"

namespace hybridarm::ui::testing {

struct StoredSession {
  std::vector<core::SessionSummary> sessions;  ///< every session of the file, oldest first
  std::vector<core::ParameterChange> changes;  ///< of the session asked for
  std::vector<core::SessionEvent> events;
  std::size_t black_boxes = 0;
};

[[nodiscard]] StoredSession readStoredSession(const std::filesystem::path& db,
                                              std::int64_t session_id);

}  // namespace hybridarm::ui::testing

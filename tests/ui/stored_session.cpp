#include "tests/ui/stored_session.h"

#include "core/store/session_review.h"

namespace hybridarm::ui::testing {

StoredSession readStoredSession(const std::filesystem::path& db, std::int64_t session_id) {
  auto review = core::SessionReview::open(db);
  StoredSession s;
  s.sessions = review->listSessions();
  if (session_id > 0) {
    s.changes = review->parameterChanges(session_id);
    s.events = review->events(session_id);
    s.black_boxes = review->blackBoxes(session_id).size();
  }
  return s;
}

}  // namespace hybridarm::ui::testing

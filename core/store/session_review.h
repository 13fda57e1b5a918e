#pragma once
/// The review API: what the UI and the CLI read from a session database. Opens its own
/// query_only connection (no writer lock; docs/storage.md says when it is read-write), so it reads
/// beside a recording SessionStore in the same or another process (WAL) and from read-only media;
/// each call sees the last commit at its start. Channels are named as in channels.h ("loop_time",
/// "J2.q"); the time axis is the loop clock (loop_time, ns). Raw loads are bit-exact; decimated
/// loads give min/max per bucket for plots. Thread: one thread at a time per object (open one per
/// thread). Throws StoreError: kNotFound for an unknown session or channel name, kCorrupt for an
/// undecodable chunk, and what openStoreDatabase() throws from open().

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/rt/telemetry_sample.h"
#include "core/store/channels.h"
#include "core/store/database_open.h"
#include "core/store/sqlite_db.h"
#include "core/store/store_types.h"

namespace hybridarm::core {

/// One channel's stored words; value(i) converts for plots and CSV.
struct ChannelSeries {
  SessionChannel channel;
  std::vector<std::uint64_t> words;
  [[nodiscard]] double value(std::size_t i) const noexcept {
    return wordToDouble(channel.type, words[i]);
  }
};

/// Samples of a time range: t_ns[i] is sample i's loop_time, channels[k].words[i] its values.
struct RawSeries {
  std::vector<std::int64_t> t_ns;
  std::vector<std::uint64_t> cycle;
  std::vector<ChannelSeries> channels;
};

/// min/max of one channel per time bucket: bucket b covers
/// [from_ns + b * bucket_ns, from_ns + (b + 1) * bucket_ns). NaN min/max where count is 0 or where
/// every sample is NaN.
struct DecimatedSeries {
  SessionChannel channel;
  std::int64_t from_ns = 0;
  double bucket_ns = 0.0;
  std::vector<double> min;
  std::vector<double> max;
  std::vector<std::uint64_t> count;
};

/// A fault's black box as the record keeps it (core/safety/black_box.h is the live one).
struct RecordedBlackBox {
  std::int64_t event_id = 0;
  std::vector<TelemetrySample> samples;
};

class SessionReview {
 public:
  /// Opens `path` read-only (options.mode is ignored).
  static std::unique_ptr<SessionReview> open(const std::filesystem::path& path,
                                             OpenOptions options = {});

  SessionReview(const SessionReview&) = delete;
  SessionReview& operator=(const SessionReview&) = delete;
  ~SessionReview();

  [[nodiscard]] std::vector<Patient> patients();
  [[nodiscard]] std::optional<Patient> patient(std::int64_t patient_id);
  /// Sessions matching `filter`, oldest first.
  [[nodiscard]] std::vector<SessionSummary> listSessions(const SessionFilter& filter = {});
  [[nodiscard]] SessionDetails session(std::int64_t session_id);
  [[nodiscard]] std::vector<SessionChannel> channels(std::int64_t session_id);
  /// The loop-time span of the recorded samples, nullopt when there are none.
  [[nodiscard]] std::optional<TimeRange> sampleSpan(std::int64_t session_id);

  /// The named channels, every sample in `range`, bit-exact.
  [[nodiscard]] RawSeries loadRaw(std::int64_t session_id, std::span<const std::string> names,
                                  TimeRange range = {});
  /// The same, one chunk at a time (bounded memory, for exports of long sessions).
  void forEachChunk(std::int64_t session_id, std::span<const std::string> names, TimeRange range,
                    const std::function<void(const RawSeries&)>& consume);
  /// min/max per bucket of each named channel over `range` (clipped to the samples' span),
  /// `buckets` >= 1: loadDecimated(id, names, BucketGrid::spanning(clipped range, buckets)).
  [[nodiscard]] std::vector<DecimatedSeries> loadDecimated(std::int64_t session_id,
                                                           std::span<const std::string> names,
                                                           TimeRange range, std::size_t buckets);
  /// min/max and count per bucket of `grid`, as given (not clipped: buckets without samples have
  /// count 0). Chunks that fall inside one bucket are answered from their stored min/max.
  /// Throws kInvalidArgument for a grid without buckets or with bucket_ns <= 0.
  [[nodiscard]] std::vector<DecimatedSeries> loadDecimated(std::int64_t session_id,
                                                           std::span<const std::string> names,
                                                           const BucketGrid& grid);
  /// Whole TelemetrySamples (every channel this build knows) in `range`; for ranges, not hours.
  [[nodiscard]] std::vector<TelemetrySample> loadSamples(std::int64_t session_id,
                                                         TimeRange range = {});

  /// Events and parameter changes with t_ns in `range`, in time order (ties: as logged).
  [[nodiscard]] std::vector<SessionEvent> events(std::int64_t session_id, TimeRange range = {});
  [[nodiscard]] std::vector<ParameterChange> parameterChanges(std::int64_t session_id,
                                                              TimeRange range = {});
  [[nodiscard]] std::vector<RecordedBlackBox> blackBoxes(std::int64_t session_id);

 private:
  explicit SessionReview(sqlite::Database db);
  [[nodiscard]] std::vector<SessionChannel> select(std::int64_t session_id,
                                                   std::span<const std::string> names);
  [[nodiscard]] std::size_t chunkCount(std::int64_t session_id, TimeRange range);

  sqlite::Database db_;
};

}  // namespace hybridarm::core

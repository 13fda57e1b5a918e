#pragma once
/// Column chunks: up to `capacity` consecutive samples held column by column (one array of words
/// per channel), their encoding (sample_codec.h) and their rows in the database (sample_chunk +
/// chunk_column for a session, black_box_column for a fault's black box).
/// Thread: a ChunkBuffer and an EncodedChunk belong to one thread; append() is allocation-free
/// and real-time safe. The write functions run inside the caller's transaction and throw
/// StoreError.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/rt/telemetry_sample.h"
#include "core/store/channels.h"
#include "core/store/sample_codec.h"
#include "core/store/sqlite_db.h"

namespace hybridarm::core {

/// Cycles per column chunk: about 8 s at 1 kHz. Large enough that the codec's tables and the
/// rows cost little per sample (4096 cycles gave 55.6 B per cycle of a device session, 8192 give
/// 54.5: docs/storage.md), small enough that a time-range read decodes little it does not need.
inline constexpr std::size_t kDefaultChunkSamples = 8192;

class ChunkBuffer {
 public:
  /// `channels` must include "cycle" and "loop_time". Throws StoreError kInvalidArgument.
  ChunkBuffer(std::vector<SessionChannel> channels, std::size_t capacity);

  /// Appends one sample; precondition !full(). Real-time safe.
  void append(const TelemetrySample& sample) noexcept;
  /// Appends samples; precondition size() + samples.size() <= capacity(). Eight samples at a
  /// time per channel: one cache line of each column per step, where one sample at a time
  /// touches a line (and a page) of every column for every sample. Real-time safe.
  void append(std::span<const TelemetrySample> samples) noexcept;
  void clear() noexcept { size_ = 0; }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] bool full() const noexcept { return size_ == capacity_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  /// The last sample's cycle; precondition !empty().
  [[nodiscard]] std::uint64_t lastCycle() const noexcept { return cycleAt(size_ - 1); }
  [[nodiscard]] const std::vector<SessionChannel>& channels() const noexcept { return channels_; }
  /// Sample i's cycle and loop time (i < size()).
  [[nodiscard]] std::uint64_t cycleAt(std::size_t i) const noexcept {
    return column(cycle_channel_)[i];
  }
  [[nodiscard]] std::int64_t timeAt(std::size_t i) const noexcept {
    return static_cast<std::int64_t>(column(time_channel_)[i]);
  }
  [[nodiscard]] std::span<const std::uint64_t> column(std::size_t channel) const noexcept {
    return {words_.data() + channel * stride_, size_};
  }

 private:
  std::vector<SessionChannel> channels_;
  std::vector<FieldRef> fields_;  // the channels' fields, compact: what append() reads
  std::size_t capacity_;
  std::size_t stride_;
  std::vector<std::uint64_t> words_;  // channel-major: channel c's words at [c * stride_, ...)
  std::size_t size_ = 0;
  std::size_t cycle_channel_ = 0;
  std::size_t time_channel_ = 0;
};

struct EncodedColumn {
  std::vector<std::uint8_t> data;
  std::optional<double> vmin;  ///< of the finite values (NaN ignored); nullopt when none
  std::optional<double> vmax;
};

struct EncodedChunk {
  std::uint64_t first_cycle = 0;
  std::size_t sample_count = 0;
  std::int64_t t_first_ns = 0;
  std::int64_t t_last_ns = 0;
  std::vector<EncodedColumn> columns;  ///< one per channel, in channel order
};

/// Sets out's chunk fields for samples [from, to) of the buffer (from < to <= size()) and sizes
/// its columns, keeping their buffers; encodeChunkColumn() then fills each column.
void beginEncodedChunk(const ChunkBuffer& buffer, std::size_t from, std::size_t to,
                       EncodedChunk& out);
/// Encodes channel c of samples [from, to) into out (its data replaced), with its range.
/// `grid_step` as in ColumnEncoder::encode.
void encodeChunkColumn(const ChunkBuffer& buffer, std::size_t c, std::size_t from, std::size_t to,
                       ColumnEncoder& encoder, EncodedColumn& out, double* grid_step = nullptr);

/// Encodes a span of samples (a black box) with the same codec.
void encodeSamples(std::span<const TelemetrySample> samples,
                   const std::vector<SessionChannel>& channels, ColumnEncoder& encoder,
                   EncodedChunk& out);

/// Inserts chunk `chunk_index` of a session, or replaces it (the recorder replaces the pieces of
/// a chunk it committed early with the whole chunk once it is full).
void writeSessionChunk(sqlite::Database& db, std::int64_t session_id, std::int64_t chunk_index,
                       const EncodedChunk& chunk);

/// Deletes chunks first..last (inclusive) of a session, every channel of them.
void deleteSessionChunks(sqlite::Database& db, std::int64_t session_id, std::int64_t first,
                         std::int64_t last, std::size_t channel_count);

/// The channels of a session as stored in session_channel, bound to this build's layout.
/// Throws StoreError kNotFound when the session has none (no such session).
[[nodiscard]] std::vector<SessionChannel> readSessionChannels(sqlite::Database& db,
                                                              std::int64_t session_id);

/// The joints a channel list covers, in order: the prefixes of the per-joint names ("J2.q").
[[nodiscard]] std::vector<std::string> jointNamesOf(const std::vector<SessionChannel>& channels);

/// Inserts the columns of a black box.
void writeBlackBoxColumns(sqlite::Database& db, std::int64_t black_box_id,
                          const EncodedChunk& chunk);

}  // namespace hybridarm::core

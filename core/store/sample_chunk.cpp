#include "core/store/sample_chunk.h"

#include "core/store/store_error.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

namespace hybridarm::core {
namespace {

template <typename T>
void rangeOf(std::span<const std::uint64_t> words, EncodedColumn& out) {
  std::size_t i = 0;
  if constexpr (std::is_floating_point_v<T>) {
    while (i < words.size() && std::isnan(std::bit_cast<T>(words[i]))) ++i;
  }
  if (i == words.size()) {
    out.vmin = out.vmax = std::nullopt;
    return;
  }
  T lo = std::bit_cast<T>(words[i]);
  T hi = lo;
  for (; i < words.size(); ++i) {
    const T v = std::bit_cast<T>(words[i]);
    lo = v < lo ? v : lo;  // a NaN fails both comparisons: skipped
    hi = v > hi ? v : hi;
  }
  out.vmin = static_cast<double>(lo);
  out.vmax = static_cast<double>(hi);
}

void columnRange(ChannelType type, std::span<const std::uint64_t> words, EncodedColumn& out) {
  switch (type) {
    case ChannelType::kF64:
      rangeOf<double>(words, out);
      break;
    case ChannelType::kI64:
      rangeOf<std::int64_t>(words, out);
      break;
    case ChannelType::kU64:
      rangeOf<std::uint64_t>(words, out);
      break;
  }
}

std::int64_t toInt64(std::uint64_t v) { return static_cast<std::int64_t>(v); }

}  // namespace

// The stride is padded by one cache line: with a power-of-two stride every channel's next word
// would map to the same L1 set, and append() would evict what it wrote a moment ago.
ChunkBuffer::ChunkBuffer(std::vector<SessionChannel> channels, std::size_t capacity)
    : channels_(std::move(channels)),
      capacity_(capacity == 0 ? 1 : capacity),
      stride_(capacity_ + 8),
      words_((capacity <= kMaxStoredSamples ? channels_.size() : 0) * stride_) {
  if (capacity > kMaxStoredSamples) {
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "a chunk holds at most " + std::to_string(kMaxStoredSamples) +
                         " samples, not " + std::to_string(capacity));
  }
  bool has_cycle = false;
  bool has_time = false;
  for (std::size_t c = 0; c < channels_.size(); ++c) {
    fields_.push_back(channels_[c].field);
    if (channels_[c].name == "cycle") {
      cycle_channel_ = c;
      has_cycle = true;
    }
    if (channels_[c].name == kTimeChannel) {
      time_channel_ = c;
      has_time = true;
    }
  }
  if (!has_cycle || !has_time) {
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "a chunk needs the cycle and loop_time channels");
  }
}

void ChunkBuffer::append(const TelemetrySample& sample) noexcept {
  std::uint64_t* dst = words_.data() + size_;
  for (const FieldRef& f : fields_) {
    *dst = readWord(sample, f);
    dst += stride_;
  }
  ++size_;
}

void ChunkBuffer::append(std::span<const TelemetrySample> samples) noexcept {
  constexpr std::size_t kGroup = 8;
  std::size_t i = 0;
  for (; i + kGroup <= samples.size(); i += kGroup) {
    const TelemetrySample* group = samples.data() + i;
    std::uint64_t* dst = words_.data() + size_;
    for (const FieldRef& f : fields_) {
      if (f.size == 8) {  // most channels: the switch in readWord() once per group
        for (std::size_t j = 0; j < kGroup; ++j) {
          std::memcpy(dst + j, reinterpret_cast<const unsigned char*>(group + j) + f.offset, 8);
        }
      } else {
        for (std::size_t j = 0; j < kGroup; ++j) dst[j] = readWord(group[j], f);
      }
      dst += stride_;
    }
    size_ += kGroup;
  }
  for (; i < samples.size(); ++i) append(samples[i]);
}

void beginEncodedChunk(const ChunkBuffer& buffer, std::size_t from, std::size_t to,
                       EncodedChunk& out) {
  out.first_cycle = buffer.cycleAt(from);
  out.sample_count = to - from;
  out.t_first_ns = buffer.timeAt(from);
  out.t_last_ns = buffer.timeAt(to - 1);
  out.columns.resize(buffer.channels().size());
}

void encodeChunkColumn(const ChunkBuffer& buffer, std::size_t c, std::size_t from, std::size_t to,
                       ColumnEncoder& encoder, EncodedColumn& out, double* grid_step) {
  out.data.clear();
  const auto words = buffer.column(c).subspan(from, to - from);
  const ChannelType type = buffer.channels()[c].type;
  columnRange(type, words, out);
  // The lowest earlier column with the same words, whichever thread encodes it: the blobs do
  // not depend on the order the columns are taken in, and the one referred to is never itself
  // a reference. Most columns differ in their first word, so the search costs little.
  for (std::size_t j = 0; j < c; ++j) {
    const auto other = buffer.column(j).subspan(from, to - from);
    if (std::equal(words.begin(), words.end(), other.begin())) {
      appendSameColumn(out.data, buffer.channels()[j].index);
      return;
    }
  }
  encoder.encode(words, out.data, type == ChannelType::kF64, grid_step);
}

void encodeSamples(std::span<const TelemetrySample> samples,
                   const std::vector<SessionChannel>& channels, ColumnEncoder& encoder,
                   EncodedChunk& out) {
  out.first_cycle = samples.empty() ? 0 : samples.front().cycle;
  out.sample_count = samples.size();
  out.t_first_ns = samples.empty() ? 0 : samples.front().loop_time_ns;
  out.t_last_ns = samples.empty() ? 0 : samples.back().loop_time_ns;
  out.columns.resize(channels.size());
  std::vector<std::uint64_t> words(samples.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    for (std::size_t i = 0; i < samples.size(); ++i)
      words[i] = readWord(samples[i], channels[c].field);
    EncodedColumn& col = out.columns[c];
    col.data.clear();
    encoder.encode(words, col.data, channels[c].type == ChannelType::kF64);
    columnRange(channels[c].type, words, col);
  }
}

void writeSessionChunk(sqlite::Database& db, std::int64_t session_id, std::int64_t chunk_index,
                       const EncodedChunk& chunk) {
  auto& head = db.cached(
      "INSERT INTO sample_chunk (session_id, chunk_index, first_cycle, sample_count, t_first_ns, "
      "t_last_ns) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6) ON CONFLICT (session_id, chunk_index) DO UPDATE SET "
      "first_cycle = excluded.first_cycle, sample_count = excluded.sample_count, "
      "t_first_ns = excluded.t_first_ns, t_last_ns = excluded.t_last_ns");
  head.bind(1, session_id)
      .bind(2, chunk_index)
      .bind(3, toInt64(chunk.first_cycle))
      .bind(4, static_cast<std::int64_t>(chunk.sample_count))
      .bind(5, chunk.t_first_ns)
      .bind(6, chunk.t_last_ns)
      .run();
  auto& column = db.cached(
      "INSERT INTO chunk_column (session_id, channel_index, chunk_index, vmin, vmax, data) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6) ON CONFLICT (session_id, channel_index, chunk_index) DO "
      "UPDATE SET "
      "vmin = excluded.vmin, vmax = excluded.vmax, data = excluded.data");
  for (std::size_t c = 0; c < chunk.columns.size(); ++c) {
    const EncodedColumn& col = chunk.columns[c];
    column.reset();
    column.bind(1, session_id)
        .bind(2, static_cast<std::int64_t>(c))
        .bind(3, chunk_index)
        .bind(4, col.vmin)
        .bind(5, col.vmax)
        .bindBlob(6, col.data)
        .run();
  }
}

std::vector<SessionChannel> readSessionChannels(sqlite::Database& db, std::int64_t session_id) {
  auto& st = db.cached(
      "SELECT channel_index, name, unit, dtype, description FROM session_channel "
      "WHERE session_id = ?1 ORDER BY channel_index");
  st.bind(1, session_id);
  std::vector<SessionChannel> out;
  while (st.step()) {
    SessionChannel c;
    c.index = static_cast<int>(st.columnInt(0));
    c.name = st.columnText(1);
    c.unit = st.columnText(2);
    if (!parseDtype(st.columnText(3), c.type)) {
      throw StoreError(StoreErrorKind::kCorrupt,
                       db.path() + ": channel " + c.name + " has an unknown dtype");
    }
    c.description = st.columnText(4);
    out.push_back(std::move(c));
  }
  st.reset();
  if (out.empty()) {
    throw StoreError(StoreErrorKind::kNotFound,
                     db.path() + ": no session " + std::to_string(session_id));
  }
  bindKnownChannels(out, jointNamesOf(out));
  return out;
}

std::vector<std::string> jointNamesOf(const std::vector<SessionChannel>& channels) {
  std::vector<std::string> joints;
  for (const SessionChannel& c : channels) {
    const auto dot = c.name.find('.');
    if (dot == std::string::npos) continue;
    std::string joint = c.name.substr(0, dot);
    if (std::find(joints.begin(), joints.end(), joint) == joints.end())
      joints.push_back(std::move(joint));
  }
  return joints;
}

void deleteSessionChunks(sqlite::Database& db, std::int64_t session_id, std::int64_t first,
                         std::int64_t last, std::size_t channel_count) {
  auto& columns = db.cached(
      "DELETE FROM chunk_column WHERE session_id = ?1 AND channel_index = ?2 AND chunk_index "
      "BETWEEN ?3 AND ?4");
  for (std::size_t c = 0; c < channel_count; ++c) {
    columns.reset();
    columns.bind(1, session_id)
        .bind(2, static_cast<std::int64_t>(c))
        .bind(3, first)
        .bind(4, last)
        .run();
  }
  auto& head =
      db.cached("DELETE FROM sample_chunk WHERE session_id = ?1 AND chunk_index BETWEEN ?2 AND ?3");
  head.bind(1, session_id).bind(2, first).bind(3, last).run();
}

void writeBlackBoxColumns(sqlite::Database& db, std::int64_t black_box_id,
                          const EncodedChunk& chunk) {
  auto& column = db.cached(
      "INSERT INTO black_box_column (black_box_id, channel_index, data) VALUES (?1, ?2, ?3)");
  for (std::size_t c = 0; c < chunk.columns.size(); ++c) {
    column.reset();
    column.bind(1, black_box_id)
        .bind(2, static_cast<std::int64_t>(c))
        .bindBlob(3, chunk.columns[c].data)
        .run();
  }
}

}  // namespace hybridarm::core

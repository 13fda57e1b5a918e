// The sample half of SessionReview: chunks of a time range, decoded column by column.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>

#include "core/store/sample_chunk.h"
#include "core/store/sample_codec.h"
#include "core/store/session_review.h"

namespace hybridarm::core {
namespace {

struct ChunkHeader {
  std::int64_t index = 0;
  std::size_t count = 0;
  std::int64_t t_first_ns = 0;
  std::int64_t t_last_ns = 0;
};

// Walks the chunks overlapping a time range, in chunk order, with one statement per channel
// stepped in lockstep. Without `with_data` a channel's blob is fetched only when asked for:
// SQLite reads a row's overflow pages at step() time, and a decimated load skips most blobs.
class ChunkCursor {
 public:
  ChunkCursor(sqlite::Database& db, std::int64_t session_id,
              const std::vector<SessionChannel>& channels, TimeRange range, bool with_data)
      : db_(db), session_id_(session_id), channels_(channels), with_data_(with_data) {
    sqlite::Statement span(db,
                           "SELECT min(chunk_index), max(chunk_index) FROM sample_chunk "
                           "WHERE session_id = ?1 AND t_last_ns >= ?2 AND t_first_ns <= ?3");
    span.bind(1, session_id).bind(2, range.from_ns).bind(3, range.to_ns);
    if (!span.step() || span.isNull(0)) return;
    const std::int64_t lo = span.columnInt(0);
    const std::int64_t hi = span.columnInt(1);
    header_ = std::make_unique<sqlite::Statement>(
        db,
        "SELECT chunk_index, sample_count, t_first_ns, t_last_ns FROM sample_chunk "
        "WHERE session_id = ?1 AND chunk_index BETWEEN ?2 AND ?3 ORDER BY chunk_index");
    header_->bind(1, session_id).bind(2, lo).bind(3, hi);
    const char* sql =
        with_data ? "SELECT chunk_index, vmin, vmax, data FROM chunk_column WHERE session_id = ?1 "
                    "AND channel_index = ?2 AND chunk_index BETWEEN ?3 AND ?4 ORDER BY chunk_index"
                  : "SELECT chunk_index, vmin, vmax FROM chunk_column WHERE session_id = ?1 "
                    "AND channel_index = ?2 AND chunk_index BETWEEN ?3 AND ?4 ORDER BY chunk_index";
    for (const SessionChannel& c : channels) {
      auto st = std::make_unique<sqlite::Statement>(db, sql);
      st->bind(1, session_id).bind(2, static_cast<std::int64_t>(c.index)).bind(3, lo).bind(4, hi);
      columns_.push_back(std::move(st));
    }
  }

  bool next() {
    if (!header_ || !header_->step()) return false;
    const std::int64_t count = header_->columnInt(1);
    if (count <= 0 || static_cast<std::uint64_t>(count) > kMaxStoredSamples) {  // #18
      throw StoreError(StoreErrorKind::kCorrupt,
                       db_.path() + ": chunk " + std::to_string(header_->columnInt(0)) +
                           " of session " + std::to_string(session_id_) + " says it holds " +
                           std::to_string(count) + " samples; at most " +
                           std::to_string(kMaxStoredSamples) + " are stored");
    }
    header_info_ = {header_->columnInt(0), static_cast<std::size_t>(count), header_->columnInt(2),
                    header_->columnInt(3)};
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      if (!columns_[k]->step() || columns_[k]->columnInt(0) != header_info_.index) {
        throw StoreError(StoreErrorKind::kCorrupt,
                         db_.path() + ": chunk " + std::to_string(header_info_.index) +
                             " of session " + std::to_string(session_id_) + " lacks channel " +
                             channels_[k].name);
      }
    }
    return true;
  }

  [[nodiscard]] const ChunkHeader& header() const noexcept { return header_info_; }
  [[nodiscard]] std::optional<double> vmin(std::size_t k) const {
    return columns_[k]->columnOptionalDouble(1);
  }
  [[nodiscard]] std::optional<double> vmax(std::size_t k) const {
    return columns_[k]->columnOptionalDouble(2);
  }

  void decode(std::size_t k, ColumnDecoder& decoder, std::vector<std::uint64_t>& out) {
    if (with_data_) {
      const auto blob = columns_[k]->columnBlob(3);
      const int same = sameColumnAs(blob);
      if (same < 0) {
        decoder.decode(blob, header_info_.count, out);
      } else {
        decodeStored(same, channels_[k].index, decoder, out);
      }
      return;
    }
    decodeStored(channels_[k].index, channels_[k].index + 1, decoder, out);
  }

 private:
  // Decodes the current chunk's column of `channel_index`, following a layout-3 blob to the
  // column it repeats, which must lie below `below` (no loop in a damaged file).
  void decodeStored(int channel_index, int below, ColumnDecoder& decoder,
                    std::vector<std::uint64_t>& out) {
    auto& st = db_.cached(
        "SELECT data FROM chunk_column WHERE session_id = ?1 AND channel_index = ?2 AND "
        "chunk_index = ?3");
    for (;;) {
      if (channel_index >= below) {
        throw StoreError(StoreErrorKind::kCorrupt,
                         db_.path() + ": a column of chunk " + std::to_string(header_info_.index) +
                             " repeats channel " + std::to_string(channel_index) +
                             ", which is not an earlier one");
      }
      st.bind(1, session_id_).bind(2, static_cast<std::int64_t>(channel_index));
      st.bind(3, header_info_.index);
      if (!st.step()) {
        st.reset();
        throw StoreError(StoreErrorKind::kCorrupt,
                         db_.path() + ": chunk " + std::to_string(header_info_.index) +
                             " lacks the column of channel " + std::to_string(channel_index));
      }
      const int same = sameColumnAs(st.columnBlob(0));
      if (same < 0) break;
      below = channel_index;
      channel_index = same;
      st.reset();
    }
    decoder.decode(st.columnBlob(0), header_info_.count, out);
    st.reset();
  }

  sqlite::Database& db_;
  std::int64_t session_id_;
  const std::vector<SessionChannel>& channels_;
  bool with_data_;
  std::unique_ptr<sqlite::Statement> header_;
  std::vector<std::unique_ptr<sqlite::Statement>> columns_;
  ChunkHeader header_info_;
};

// A BucketGrid with the sample-to-bucket assignment of a decoded chunk: bucket b covers
// [from + b * width, from + (b + 1) * width), and [from, to] all of them.
struct Buckets {
  explicit Buckets(const BucketGrid& grid)
      : from(grid.from_ns), to(grid.lastNs()), count(grid.count), width(grid.bucket_ns) {}

  [[nodiscard]] std::size_t index(std::int64_t t) const noexcept {
    return std::min(count - 1, static_cast<std::size_t>(static_cast<double>(t - from) / width));
  }

  // The smallest time in bucket b (index() is monotonic in t): computed, then corrected by the
  // same division index() does, so that both agree to the nanosecond.
  [[nodiscard]] std::int64_t firstTimeIn(std::size_t b) const noexcept {
    auto t = from + static_cast<std::int64_t>(std::ceil(static_cast<double>(b) * width));
    while (t > from && index(t - 1) >= b) --t;
    while (index(t) < b) ++t;
    return t;
  }

  // Each sample's bucket, `count` outside [from, to]. The loop clock rises: the previous
  // sample's bucket, with the span of times it holds, answers almost every sample without a
  // division.
  void assign(const std::vector<std::uint64_t>& t_words,
              std::vector<std::size_t>& bucket_of) const {
    bucket_of.resize(t_words.size());
    std::size_t b = 0;
    std::int64_t b_first = 1;
    std::int64_t b_end = 0;
    for (std::size_t i = 0; i < t_words.size(); ++i) {
      const auto t = static_cast<std::int64_t>(t_words[i]);
      if (t < from || t > to) {
        bucket_of[i] = count;
        continue;
      }
      if (t < b_first || t >= b_end) {
        b = index(t);
        b_first = firstTimeIn(b);
        b_end = b + 1 < count ? firstTimeIn(b + 1) : std::numeric_limits<std::int64_t>::max();
      }
      bucket_of[i] = b;
    }
  }

  std::int64_t from;
  std::int64_t to;
  std::size_t count;
  double width;
};

// Adds n samples with this min/max (NaN: none of them a number) to bucket b.
void merge(DecimatedSeries& d, std::size_t b, std::uint64_t n, double lo, double hi) {
  d.count[b] += n;
  if (std::isnan(lo)) return;
  d.min[b] = std::isnan(d.min[b]) ? lo : std::min(d.min[b], lo);
  d.max[b] = std::isnan(d.max[b]) ? hi : std::max(d.max[b], hi);
}

// Adds a chunk's values to their buckets: min/max over the values that are not NaN, counts over
// all. Runs of samples in one bucket are reduced first, then merged.
template <typename T>
void accumulate(DecimatedSeries& d, const std::vector<std::size_t>& bucket_of,
                const std::vector<std::uint64_t>& words, std::size_t outside) {
  std::size_t i = 0;
  const std::size_t n = bucket_of.size();
  while (i < n) {
    const std::size_t b = bucket_of[i];
    std::size_t j = i;
    bool any = false;
    T lo{};
    T hi{};
    for (; j < n && bucket_of[j] == b; ++j) {
      const T v = std::bit_cast<T>(words[j]);
      if constexpr (std::is_floating_point_v<T>) {
        if (std::isnan(v)) continue;
      }
      lo = any && lo < v ? lo : v;
      hi = any && hi > v ? hi : v;
      any = true;
    }
    if (b != outside) {
      constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
      merge(d, b, j - i, any ? static_cast<double>(lo) : kNaN,
            any ? static_cast<double>(hi) : kNaN);
    }
    i = j;
  }
}

void accumulateColumn(DecimatedSeries& d, const std::vector<std::size_t>& bucket_of,
                      const std::vector<std::uint64_t>& words, std::size_t outside) {
  switch (d.channel.type) {
    case ChannelType::kF64:
      accumulate<double>(d, bucket_of, words, outside);
      break;
    case ChannelType::kI64:
      accumulate<std::int64_t>(d, bucket_of, words, outside);
      break;
    case ChannelType::kU64:
      accumulate<std::uint64_t>(d, bucket_of, words, outside);
      break;
  }
}

// The time or cycle channel, which every read relies on: present, of its one dtype, and so
// bound to this build's sample layout (#18: a loop_time stored as another dtype was dropped
// from the known channels, and loadSamples then searched past the end of its list for it).
SessionChannel findAxis(const std::vector<SessionChannel>& all, std::string_view name,
                        ChannelType type) {
  for (const SessionChannel& c : all) {
    if (c.name != name) continue;
    if (c.type != type || !c.known) {
      throw StoreError(StoreErrorKind::kCorrupt, "the session's '" + std::string(name) +
                                                     "' channel has dtype " +
                                                     std::string(dtypeName(c.type)) + ", not " +
                                                     std::string(dtypeName(type)));
    }
    return c;
  }
  throw StoreError(StoreErrorKind::kCorrupt,
                   "the session has no '" + std::string(name) + "' channel");
}

}  // namespace

void SessionReview::forEachChunk(std::int64_t session_id, std::span<const std::string> names,
                                 TimeRange range,
                                 const std::function<void(const RawSeries&)>& consume) {
  const std::vector<SessionChannel> all = readSessionChannels(db_, session_id);
  std::vector<SessionChannel> cols{findAxis(all, kTimeChannel, ChannelType::kI64),
                                   findAxis(all, "cycle", ChannelType::kU64)};
  const std::vector<SessionChannel> wanted = select(session_id, names);
  cols.insert(cols.end(), wanted.begin(), wanted.end());
  ChunkCursor cursor(db_, session_id, cols, range, true);
  ColumnDecoder decoder;
  std::vector<std::vector<std::uint64_t>> words(cols.size());
  RawSeries piece;
  for (const SessionChannel& c : wanted) piece.channels.push_back({c, {}});
  while (cursor.next()) {
    for (std::size_t k = 0; k < cols.size(); ++k) cursor.decode(k, decoder, words[k]);
    piece.t_ns.clear();
    piece.cycle.clear();
    for (auto& ch : piece.channels) ch.words.clear();
    const std::size_t n = cursor.header().count;
    bool all_in_range = true;
    for (std::size_t i = 0; i < n; ++i)
      all_in_range = all_in_range && range.contains(static_cast<std::int64_t>(words[0][i]));
    if (all_in_range) {
      // The whole chunk: its decoded columns are moved over as they are.
      piece.t_ns.resize(n);
      std::memcpy(piece.t_ns.data(), words[0].data(), n * sizeof(std::uint64_t));
      piece.cycle.swap(words[1]);
      for (std::size_t k = 0; k < wanted.size(); ++k) piece.channels[k].words.swap(words[k + 2]);
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        const auto t = static_cast<std::int64_t>(words[0][i]);
        if (!range.contains(t)) continue;
        piece.t_ns.push_back(t);
        piece.cycle.push_back(words[1][i]);
        for (std::size_t k = 0; k < wanted.size(); ++k)
          piece.channels[k].words.push_back(words[k + 2][i]);
      }
    }
    if (!piece.t_ns.empty()) consume(piece);
  }
}

RawSeries SessionReview::loadRaw(std::int64_t session_id, std::span<const std::string> names,
                                 TimeRange range) {
  RawSeries out;
  bool first = true;
  forEachChunk(session_id, names, range, [&](const RawSeries& piece) {
    if (first) {
      for (const auto& ch : piece.channels) out.channels.push_back({ch.channel, {}});
      first = false;
    }
    out.t_ns.insert(out.t_ns.end(), piece.t_ns.begin(), piece.t_ns.end());
    out.cycle.insert(out.cycle.end(), piece.cycle.begin(), piece.cycle.end());
    for (std::size_t k = 0; k < piece.channels.size(); ++k) {
      out.channels[k].words.insert(out.channels[k].words.end(), piece.channels[k].words.begin(),
                                   piece.channels[k].words.end());
    }
  });
  if (first) {
    for (const SessionChannel& c : select(session_id, names)) out.channels.push_back({c, {}});
  }
  return out;
}

std::vector<DecimatedSeries> SessionReview::loadDecimated(std::int64_t session_id,
                                                          std::span<const std::string> names,
                                                          TimeRange range, std::size_t buckets) {
  if (buckets == 0)
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "a decimated load needs at least one bucket");
  const auto span = sampleSpan(session_id);
  const std::int64_t from = span ? std::max(range.from_ns, span->from_ns) : 0;
  const std::int64_t to = span ? std::min(range.to_ns, span->to_ns) : -1;
  if (from > to) {
    std::vector<DecimatedSeries> out;
    for (const SessionChannel& c : select(session_id, names))
      out.push_back({c, 0, 0.0, {}, {}, {}});
    return out;
  }
  return loadDecimated(session_id, names, BucketGrid::spanning(from, to, buckets));
}

std::vector<DecimatedSeries> SessionReview::loadDecimated(std::int64_t session_id,
                                                          std::span<const std::string> names,
                                                          const BucketGrid& buckets) {
  if (buckets.count == 0 || !(buckets.bucket_ns > 0.0))
    throw StoreError(StoreErrorKind::kInvalidArgument,
                     "a decimated load needs at least one bucket of positive width");
  const std::vector<SessionChannel> all = readSessionChannels(db_, session_id);
  const std::vector<SessionChannel> wanted = select(session_id, names);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<DecimatedSeries> out;
  out.reserve(wanted.size());
  for (const SessionChannel& c : wanted) {
    out.push_back({c, buckets.from_ns, buckets.bucket_ns, std::vector<double>(buckets.count, kNaN),
                   std::vector<double>(buckets.count, kNaN),
                   std::vector<std::uint64_t>(buckets.count, 0)});
  }
  const Buckets grid(buckets);
  std::vector<SessionChannel> cols{findAxis(all, kTimeChannel, ChannelType::kI64)};
  cols.insert(cols.end(), wanted.begin(), wanted.end());
  // Few buckets: most chunks fall inside one and only their min/max is read, so blobs are fetched
  // one by one when needed. Many buckets: nearly every chunk is decoded, read in one scan.
  const auto chunks = chunkCount(session_id, {grid.from, grid.to});
  ChunkCursor cursor(db_, session_id, cols, {grid.from, grid.to}, grid.count * 2 > chunks);
  ColumnDecoder decoder;
  std::vector<std::uint64_t> t_words;
  std::vector<std::uint64_t> v_words;
  std::vector<std::size_t> bucket_of;  // per sample; `count` for a sample outside the grid
  while (cursor.next()) {
    const ChunkHeader& h = cursor.header();
    if (h.t_first_ns >= grid.from && h.t_last_ns <= grid.to &&
        grid.index(h.t_first_ns) == grid.index(h.t_last_ns)) {
      const std::size_t b = grid.index(h.t_first_ns);
      for (std::size_t k = 0; k < wanted.size(); ++k) {
        const auto lo = cursor.vmin(k + 1);
        merge(out[k], b, h.count, lo ? *lo : kNaN, lo ? *cursor.vmax(k + 1) : kNaN);
      }
      continue;
    }
    cursor.decode(0, decoder, t_words);
    grid.assign(t_words, bucket_of);
    for (std::size_t k = 0; k < wanted.size(); ++k) {
      cursor.decode(k + 1, decoder, v_words);
      accumulateColumn(out[k], bucket_of, v_words, grid.count);
    }
  }
  return out;
}

std::vector<TelemetrySample> SessionReview::loadSamples(std::int64_t session_id, TimeRange range) {
  std::vector<SessionChannel> cols = readSessionChannels(db_, session_id);
  const SessionChannel time = findAxis(cols, kTimeChannel, ChannelType::kI64);
  std::erase_if(cols, [](const SessionChannel& c) { return !c.known; });
  ChunkCursor cursor(db_, session_id, cols, range, true);
  ColumnDecoder decoder;
  std::vector<std::vector<std::uint64_t>> words(cols.size());
  std::vector<TelemetrySample> out;
  while (cursor.next()) {
    for (std::size_t k = 0; k < cols.size(); ++k) cursor.decode(k, decoder, words[k]);
    std::size_t time_k = 0;
    while (cols[time_k].index != time.index) ++time_k;
    for (std::size_t i = 0; i < cursor.header().count; ++i) {
      if (!range.contains(static_cast<std::int64_t>(words[time_k][i]))) continue;
      TelemetrySample& s = out.emplace_back();
      for (std::size_t k = 0; k < cols.size(); ++k) writeWord(s, cols[k].field, words[k][i]);
    }
  }
  return out;
}

}  // namespace hybridarm::core

#pragma once
/// CSV export of a session (docs/storage.md, "CSV export"). The samples file starts with '#'
/// comment lines (session, patient code, therapist, times, end reason, software version), then a
/// header row "t [s],cycle [-],...,J2.q [rad],..." with every column's unit, then one row per
/// sample. Values are lossless: doubles in the shortest form that reads back to the same bits
/// (NaN payloads and signs excepted: "nan"), integers as integers; t is loop_time / 1e9 written
/// exactly. Units are the store's (SI, kPa gauge, angles in rad): nothing is converted at export.
/// The events file lists events and parameter changes in time order. With pseudonymize, names
/// (patient, therapist, actors) and free text (patient notes, therapist notes) are left out;
/// the patient's pseudonymous code stays. No text cell starts like a spreadsheet formula (= + - @,
/// tab, CR) unless it is a number: such a cell is quoted behind an apostrophe (#18).
/// Thread: the review's. Throws StoreError (kNotFound for an unknown session or channel) and
/// std::ios_base::failure if the stream fails with exceptions enabled.

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "core/store/session_review.h"

namespace hybridarm::core {

struct CsvExportOptions {
  std::vector<std::string> channels;  ///< names as in channels.h; empty: every channel
  bool pseudonymize = false;
  TimeRange range;  ///< loop time
};

/// Writes the samples; returns the number of rows.
std::uint64_t exportSamplesCsv(SessionReview& review, std::int64_t session_id,
                               const CsvExportOptions& options, std::ostream& out);

/// Writes `buckets` (>= 1) equal time buckets over the session's samples in options.range:
/// the '#' lines, then "bucket_start [s],bucket_end [s],samples [-]" and each channel's
/// "<name> min [unit]" and "<name> max [unit]", one row per bucket, its first and last ns as
/// seconds (loop time, nine decimals) and the min/max of its samples (empty where none is a
/// number). SessionReview::loadDecimated, the API the review plot draws from (#17). Returns the
/// number of rows. Throws kInvalidArgument for 0 buckets.
std::uint64_t exportDecimatedCsv(SessionReview& review, std::int64_t session_id,
                                 const CsvExportOptions& options, std::size_t buckets,
                                 std::ostream& out);

/// Writes the events and parameter changes; returns the number of rows.
std::uint64_t exportEventsCsv(SessionReview& review, std::int64_t session_id,
                              const CsvExportOptions& options, std::ostream& out);

/// Seconds with nine decimals, exactly: -1'500'000'001 ns gives "-1.500000001".
[[nodiscard]] std::string formatSeconds(std::int64_t ns);
/// An instant as ISO 8601 UTC, "2026-12-14T09:30:00.123Z".
[[nodiscard]] std::string formatUnixNs(std::int64_t unix_ns);

}  // namespace hybridarm::core

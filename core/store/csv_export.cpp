#include "core/store/csv_export.h"

#include <time.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace hybridarm::core {
namespace {

constexpr std::int64_t kNsPerSecond = 1'000'000'000;

// A spreadsheet runs a cell that starts with one of these as a formula (CSV injection): '=', '+',
// '-', '@', and tab or carriage return, which some strip before they look (#18).
bool startsLikeAFormula(std::string_view text) {
  return !text.empty() && std::string_view("=+-@\t\r").find(text.front()) != std::string_view::npos;
}

bool isNumber(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

// RFC 4180 quoting; a cell that would start like a formula and is no number gets a leading
// apostrophe, inside quotes: a spreadsheet shows it as text (quotes alone do not stop it).
std::string csvField(std::string_view text) {
  const bool formula = startsLikeAFormula(text) && !isNumber(text);
  if (!formula && text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = formula ? "\"'" : "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

// Free text in a '#' comment line: a spreadsheet splits the line at its commas too, so a line
// break becomes a space and every piece after a comma that would start like a formula gets the
// apostrophe.
std::string commentText(std::string_view text) {
  std::string out;
  bool cell_start = false;
  for (const char c : text) {
    const char d = c == '\r' || c == '\n' ? ' ' : c;
    if (cell_start && startsLikeAFormula(std::string_view(&d, 1))) out += '\'';
    out += d;
    cell_start = d == ',';
  }
  return out;
}

// Shortest round-trip form: std::to_chars reads back to the same double, bit for bit.
void appendWord(std::string& line, ChannelType type, std::uint64_t word) {
  std::array<char, 32> buf{};
  std::to_chars_result r{};
  switch (type) {
    case ChannelType::kF64:
      r = std::to_chars(buf.data(), buf.data() + buf.size(), std::bit_cast<double>(word));
      break;
    case ChannelType::kI64:
      r = std::to_chars(buf.data(), buf.data() + buf.size(), static_cast<std::int64_t>(word));
      break;
    case ChannelType::kU64:
      r = std::to_chars(buf.data(), buf.data() + buf.size(), word);
      break;
  }
  line.append(buf.data(), r.ptr);
}

void writeComments(SessionReview& review, const SessionDetails& d, const CsvExportOptions& options,
                   std::ostream& out) {
  const SessionSummary& s = d.summary;
  const auto patient = review.patient(s.patient_id);
  out << "# HybridArm session " << s.id << "\n";
  out << "# patient: " << commentText(s.patient_code);
  if (!options.pseudonymize && patient && !patient->info.name.empty())
    out << " (" << commentText(patient->info.name) << ")";
  if (patient && patient->info.birth_year) out << ", born " << *patient->info.birth_year;
  if (patient) out << ", affected side " << toString(patient->info.affected_side);
  out << "\n";
  if (!options.pseudonymize) out << "# therapist: " << commentText(s.therapist) << "\n";
  out << "# started: " << formatUnixNs(s.started_unix_ns);
  if (s.ended_unix_ns) out << ", ended: " << formatUnixNs(*s.ended_unix_ns);
  out << ", end reason: " << (s.end_reason ? toString(*s.end_reason) : std::string_view("open"))
      << "\n";
  if (!s.incomplete_reason.empty())
    out << "# incomplete: " << commentText(s.incomplete_reason) << "\n";
  out << "# samples written " << s.samples_written << ", dropped " << s.samples_dropped << ", lost "
      << s.samples_lost << "\n";
  std::array<char, 32> duration{};
  std::snprintf(duration.data(), duration.size(), "%.3f", sessionDurationS(s));
  out << "# duration: " << duration.data() << " s of the loop's clock (cycles / rate)\n";
  out << "# device " << commentText(s.device_kind) << " (" << commentText(s.device_name)
      << "), profile " << commentText(s.profile_name) << ", mode " << commentText(s.mode) << ", "
      << s.rate_hz << " Hz, HybridArm " << commentText(s.software_version) << "\n";
  out << "# t [s] = loop_time / 1e9 (the control loop's clock since the session's first cycle); "
         "SI units, pressures kPa gauge, angles rad\n";
}

}  // namespace

std::string formatSeconds(std::int64_t ns) {
  const bool negative = ns < 0;
  // Magnitude in unsigned arithmetic, so that INT64_MIN is representable.
  const std::uint64_t mag =
      negative ? 0U - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  std::array<char, 40> buf{};
  std::snprintf(buf.data(), buf.size(), "%s%" PRIu64 ".%09" PRIu64, negative ? "-" : "",
                mag / kNsPerSecond, mag % kNsPerSecond);
  return buf.data();
}

std::string formatUnixNs(std::int64_t unix_ns) {
  std::int64_t seconds = unix_ns / kNsPerSecond;
  std::int64_t rem = unix_ns % kNsPerSecond;
  if (rem < 0) {
    rem += kNsPerSecond;
    --seconds;
  }
  const auto t = static_cast<time_t>(seconds);
  tm utc{};
  gmtime_r(&t, &utc);
  std::array<char, 48> buf{};
  std::snprintf(buf.data(), buf.size(), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<int>(rem / 1'000'000));
  return buf.data();
}

namespace {

// The caller's channels in the caller's order, or every channel; an unknown name is refused
// before anything is written.
std::vector<SessionChannel> chosenColumns(SessionReview& review, std::int64_t session_id,
                                          const CsvExportOptions& options) {
  std::vector<SessionChannel> columns = review.channels(session_id);
  if (options.channels.empty()) return columns;
  std::vector<SessionChannel> chosen;
  for (const std::string& name : options.channels) {
    const auto it = std::find_if(columns.begin(), columns.end(),
                                 [&](const SessionChannel& c) { return c.name == name; });
    if (it == columns.end()) {
      throw StoreError(StoreErrorKind::kNotFound, "session " + std::to_string(session_id) +
                                                      " has no channel '" + name +
                                                      "'; `sessions show` lists them");
    }
    chosen.push_back(*it);
  }
  return chosen;
}

std::vector<std::string> namesOf(const std::vector<SessionChannel>& columns) {
  std::vector<std::string> names;
  names.reserve(columns.size());
  for (const SessionChannel& c : columns) names.push_back(c.name);
  return names;
}

void appendDouble(std::string& line, double v) {
  if (std::isnan(v)) return;  // an empty cell: no sample of the bucket is a number
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  line.append(buf.data(), r.ptr);
}

}  // namespace

std::uint64_t exportSamplesCsv(SessionReview& review, std::int64_t session_id,
                               const CsvExportOptions& options, std::ostream& out) {
  const SessionDetails details = review.session(session_id);
  const std::vector<SessionChannel> columns = chosenColumns(review, session_id, options);
  writeComments(review, details, options, out);
  std::string line = "t [s]";
  for (const SessionChannel& c : columns) line += "," + csvField(c.name + " [" + c.unit + "]");
  out << line << "\n";
  std::uint64_t rows = 0;
  review.forEachChunk(session_id, namesOf(columns), options.range, [&](const RawSeries& piece) {
    for (std::size_t i = 0; i < piece.t_ns.size(); ++i) {
      line = formatSeconds(piece.t_ns[i]);
      for (const ChannelSeries& ch : piece.channels) {
        line += ',';
        appendWord(line, ch.channel.type, ch.words[i]);
      }
      line += '\n';
      out << line;
    }
    rows += piece.t_ns.size();
  });
  return rows;
}

std::uint64_t exportDecimatedCsv(SessionReview& review, std::int64_t session_id,
                                 const CsvExportOptions& options, std::size_t buckets,
                                 std::ostream& out) {
  const SessionDetails details = review.session(session_id);
  const std::vector<SessionChannel> columns = chosenColumns(review, session_id, options);
  const auto series = review.loadDecimated(session_id, namesOf(columns), options.range, buckets);
  writeComments(review, details, options, out);
  out << "# decimated: " << buckets
      << " equal buckets of loop time, each channel's min and max over the bucket's samples\n";
  std::string line = "bucket_start [s],bucket_end [s],samples [-]";
  for (const SessionChannel& c : columns) {
    line += "," + csvField(c.name + " min [" + c.unit + "]");
    line += "," + csvField(c.name + " max [" + c.unit + "]");
  }
  out << line << "\n";
  if (series.empty() || series.front().count.empty()) return 0;
  const DecimatedSeries& first = series.front();
  const BucketGrid grid{first.from_ns, first.bucket_ns, first.count.size()};
  for (std::size_t b = 0; b < grid.count; ++b) {
    const std::int64_t end = b + 1 < grid.count ? grid.firstNs(b + 1) - 1 : grid.lastNs();
    line = formatSeconds(grid.firstNs(b)) + "," + formatSeconds(end) + "," +
           std::to_string(first.count[b]);
    for (const DecimatedSeries& d : series) {
      line += ',';
      appendDouble(line, d.min[b]);
      line += ',';
      appendDouble(line, d.max[b]);
    }
    line += '\n';
    out << line;
  }
  return grid.count;
}

std::uint64_t exportEventsCsv(SessionReview& review, std::int64_t session_id,
                              const CsvExportOptions& options, std::ostream& out) {
  const auto events = review.events(session_id, options.range);
  const auto changes = review.parameterChanges(session_id, options.range);
  out << "t [s],record,kind,code,text,old_value,new_value,actor,actor_name\n";
  std::size_t e = 0;
  std::size_t c = 0;
  std::uint64_t rows = 0;
  while (e < events.size() || c < changes.size()) {
    // Merge by time; at equal times events first, each list in the order it was logged.
    const bool take_event =
        c >= changes.size() || (e < events.size() && events[e].t_ns <= changes[c].t_ns);
    std::string line;
    if (take_event) {
      const SessionEvent& ev = events[e++];
      const bool free_text = ev.kind == EventKind::kNote;
      line = formatSeconds(ev.t_ns) + ",event," + std::string(toString(ev.kind)) + "," +
             (ev.code ? std::to_string(*ev.code) : "") + "," +
             csvField(options.pseudonymize && free_text ? "" : ev.text) + ",,," +
             std::string(toString(ev.actor)) + "," +
             csvField(options.pseudonymize ? "" : ev.actor_name);
    } else {
      const ParameterChange& pc = changes[c++];
      line = formatSeconds(pc.t_ns) + ",parameter," + csvField(pc.name) + ",,," +
             csvField(pc.old_value_json) + "," + csvField(pc.new_value_json) + "," +
             std::string(toString(pc.actor)) + "," +
             csvField(options.pseudonymize ? "" : pc.actor_name);
    }
    out << line << "\n";
    ++rows;
  }
  return rows;
}

}  // namespace hybridarm::core

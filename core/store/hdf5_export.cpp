#include "core/store/hdf5_export.h"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <utility>

#include "core/store/csv_export.h"
#include "core/store/file_permissions.h"

namespace hybridarm::core {
namespace {

// Chunks of 8192 values: one recorder chunk, 64 KiB, the size HDF5's chunk cache handles well.
constexpr hsize_t kChunkValues = 8192;
constexpr int kFormatVersion = 1;

/// One HDF5 identifier, closed with its own close function.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}
  Handle& operator=(Handle&&) = delete;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  [[nodiscard]] hid_t get() const noexcept { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// Collects HDF5's own words for the innermost failure (its stack is not printed).
herr_t lastMessage(unsigned /*n*/, const H5E_error2_t* err, void* out) {
  if (err->desc != nullptr) *static_cast<std::string*>(out) = err->desc;
  return 0;
}

class Writer {
 public:
  explicit Writer(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what) const {
    std::string detail;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, lastMessage, &detail);
    throw StoreError(StoreErrorKind::kIo, "HDF5 export to " + file_.string() + ": cannot " + what +
                                              (detail.empty() ? "" : " (" + detail + ")"));
  }
  Handle check(hid_t id, herr_t (*close)(hid_t), const std::string& what) const {
    if (id < 0) fail(what);
    return {id, close};
  }
  void check(herr_t rc, const std::string& what) const {
    if (rc < 0) fail(what);
  }
  [[nodiscard]] const std::filesystem::path& file() const noexcept { return file_; }

 private:
  std::filesystem::path file_;
};

Handle stringType(const Writer& w) {
  Handle type = w.check(H5Tcopy(H5T_C_S1), H5Tclose, "make a string type");
  w.check(H5Tset_size(type.get(), H5T_VARIABLE), "make a string type");
  w.check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "make a string type");
  return type;
}

void writeAttribute(const Writer& w, hid_t object, const std::string& name, hid_t type,
                    const void* value) {
  const Handle space = w.check(H5Screate(H5S_SCALAR), H5Sclose, "make a scalar space");
  const Handle attr =
      w.check(H5Acreate2(object, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "create attribute " + name);
  w.check(H5Awrite(attr.get(), type, value), "write attribute " + name);
}

void attr(const Writer& w, hid_t object, const std::string& name, const std::string& value) {
  const Handle type = stringType(w);
  const char* text = value.c_str();
  writeAttribute(w, object, name, type.get(), &text);
}

void attr(const Writer& w, hid_t object, const std::string& name, std::int64_t value) {
  writeAttribute(w, object, name, H5T_NATIVE_INT64, &value);
}

void attr(const Writer& w, hid_t object, const std::string& name, double value) {
  writeAttribute(w, object, name, H5T_NATIVE_DOUBLE, &value);
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

void writePatient(const Writer& w, hid_t root, SessionReview& review, const SessionSummary& s,
                  bool pseudonymize) {
  attr(w, root, "patient_code", s.patient_code);
  const auto patient = review.patient(s.patient_id);
  if (!patient) return;
  if (!pseudonymize && !patient->info.name.empty())
    attr(w, root, "patient_name", patient->info.name);
  if (patient->info.birth_year)
    attr(w, root, "patient_birth_year", static_cast<std::int64_t>(*patient->info.birth_year));
  attr(w, root, "patient_affected_side", std::string(toString(patient->info.affected_side)));
}

void writeMetadata(const Writer& w, hid_t root, SessionReview& review, const SessionDetails& d,
                   bool pseudonymize) {
  const SessionSummary& s = d.summary;
  attr(w, root, "format", std::string("hybridarm-session"));
  attr(w, root, "format_version", static_cast<std::int64_t>(kFormatVersion));
  attr(w, root, "session_id", s.id);
  writePatient(w, root, review, s, pseudonymize);
  if (!pseudonymize) attr(w, root, "therapist", s.therapist);
  attr(w, root, "started_utc", formatUnixNs(s.started_unix_ns));
  attr(w, root, "started_unix_ns", s.started_unix_ns);
  if (s.ended_unix_ns) {
    attr(w, root, "ended_utc", formatUnixNs(*s.ended_unix_ns));
    attr(w, root, "ended_unix_ns", *s.ended_unix_ns);
  }
  attr(w, root, "end_reason", std::string(s.end_reason ? toString(*s.end_reason) : "open"));
  attr(w, root, "incomplete_reason", s.incomplete_reason);
  attr(w, root, "samples_written", s.samples_written);
  attr(w, root, "samples_dropped", s.samples_dropped);
  attr(w, root, "samples_lost", s.samples_lost);
  attr(w, root, "duration_s", sessionDurationS(s));
  attr(w, root, "device_kind", s.device_kind);
  attr(w, root, "device_name", s.device_name);
  attr(w, root, "profile_name", s.profile_name);
  attr(w, root, "profile_sha256", d.profile_sha256);
  attr(w, root, "profile_json", d.profile_json);
  attr(w, root, "parameters_json", d.parameters_json);
  attr(w, root, "safety_limits_json", d.safety_limits_json);
  attr(w, root, "mode", s.mode);
  attr(w, root, "rate_hz", s.rate_hz);
  attr(w, root, "software_version", s.software_version);
  attr(w, root, "joint_names", joined(d.joint_names));
  attr(w, root, "time_axis", std::string("/channels/loop_time [ns], the control loop's clock"));
  attr(w, root, "units", std::string("SI; pressures kPa gauge; angles rad"));
}

hid_t memType(ChannelType type) {
  switch (type) {
    case ChannelType::kF64:
      return H5T_NATIVE_DOUBLE;
    case ChannelType::kI64:
      return H5T_NATIVE_INT64;
    case ChannelType::kU64:
      return H5T_NATIVE_UINT64;
  }
  return H5T_NATIVE_UINT64;
}

/// One channel's dataset, extended by each chunk the review hands over.
struct ChannelDataset {
  Handle dataset;
  ChannelType type;
  hsize_t size = 0;
};

ChannelDataset createChannel(const Writer& w, hid_t group, const SessionChannel& c) {
  const hsize_t initial = 0;
  const hsize_t unlimited = H5S_UNLIMITED;
  const Handle space = w.check(H5Screate_simple(1, &initial, &unlimited), H5Sclose,
                               "make the space of channel " + c.name);
  const Handle props = w.check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "make dataset properties");
  w.check(H5Pset_chunk(props.get(), 1, &kChunkValues), "set the chunk size of " + c.name);
  // deflate is in every HDF5 build MATLAB and h5py ship; shuffle groups the bytes of each value.
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    w.check(H5Pset_shuffle(props.get()), "set shuffle on " + c.name);
    w.check(H5Pset_deflate(props.get(), 1), "set deflate on " + c.name);
  }
  Handle dataset = w.check(H5Dcreate2(group, c.name.c_str(), memType(c.type), space.get(),
                                      H5P_DEFAULT, props.get(), H5P_DEFAULT),
                           H5Dclose, "create dataset /channels/" + c.name);
  attr(w, dataset.get(), "unit", c.unit);
  attr(w, dataset.get(), "description", c.description);
  attr(w, dataset.get(), "dtype", std::string(dtypeName(c.type)));
  return {std::move(dataset), c.type, 0};
}

void append(const Writer& w, ChannelDataset& ds, const std::vector<std::uint64_t>& words) {
  const hsize_t start = ds.size;
  const hsize_t count = words.size();
  ds.size += count;
  w.check(H5Dset_extent(ds.dataset.get(), &ds.size), "extend a channel");
  const Handle file_space = w.check(H5Dget_space(ds.dataset.get()), H5Sclose, "select samples");
  w.check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr),
          "select samples");
  const Handle mem_space =
      w.check(H5Screate_simple(1, &count, nullptr), H5Sclose, "select samples");
  // The words are the values' bit patterns, so each is written as its own type.
  w.check(H5Dwrite(ds.dataset.get(), memType(ds.type), mem_space.get(), file_space.get(),
                   H5P_DEFAULT, words.data()),
          "write samples");
}

/// The channels named, in that order; an unknown name is refused before the file is made.
std::vector<SessionChannel> chosenChannels(SessionReview& review, std::int64_t session_id,
                                           const std::vector<std::string>& names) {
  const std::vector<SessionChannel> all = review.channels(session_id);
  std::vector<SessionChannel> chosen;
  for (const std::string& name : names) {
    const auto it = std::find_if(all.begin(), all.end(),
                                 [&](const SessionChannel& c) { return c.name == name; });
    if (it == all.end()) {
      throw StoreError(StoreErrorKind::kNotFound, "session " + std::to_string(session_id) +
                                                      " has no channel '" + name +
                                                      "'; `sessions show` lists them");
    }
    chosen.push_back(*it);
  }
  return chosen;
}

/// The chosen channels, loop_time first when the choice lacks it (it is the time axis).
std::vector<std::string> channelNames(SessionReview& review, std::int64_t session_id,
                                      const std::vector<std::string>& chosen) {
  std::vector<std::string> names = chosen;
  if (names.empty()) {
    for (const SessionChannel& c : review.channels(session_id)) names.push_back(c.name);
  }
  if (std::find(names.begin(), names.end(), kTimeChannel) == names.end())
    names.insert(names.begin(), std::string(kTimeChannel));
  return names;
}

std::uint64_t writeChannels(const Writer& w, hid_t root, SessionReview& review,
                            std::int64_t session_id, const Hdf5ExportOptions& options) {
  const std::vector<std::string> names = channelNames(review, session_id, options.channels);
  const Handle group = w.check(H5Gcreate2(root, "channels", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                               H5Gclose, "create group /channels");
  // Before the first chunk, so that a session without samples still has its (empty) channels.
  std::vector<ChannelDataset> datasets;
  for (const SessionChannel& c : chosenChannels(review, session_id, names))
    datasets.push_back(createChannel(w, group.get(), c));
  std::uint64_t samples = 0;
  review.forEachChunk(session_id, names, options.range, [&](const RawSeries& piece) {
    for (std::size_t k = 0; k < piece.channels.size(); ++k)
      append(w, datasets[k], piece.channels[k].words);
    samples += piece.t_ns.size();
  });
  return samples;
}

/// A compound table of `rows` records of `Row`, one vlen string or integer member each.
template <typename Row>
void writeTable(const Writer& w, hid_t root, const char* name, hid_t type,
                const std::vector<Row>& rows) {
  const hsize_t n = rows.size();
  const Handle space = w.check(H5Screate_simple(1, &n, nullptr), H5Sclose, "make a table space");
  const Handle dataset =
      w.check(H5Dcreate2(root, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              H5Dclose, std::string("create dataset /") + name);
  if (n > 0)
    w.check(H5Dwrite(dataset.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()),
            std::string("write /") + name);
}

struct EventRow {
  std::int64_t t_ns;
  const char* kind;
  std::int64_t code;
  std::uint8_t has_code;
  const char* text;
  const char* actor;
  const char* actor_name;
};

std::uint64_t writeEvents(const Writer& w, hid_t root, const std::vector<SessionEvent>& events,
                          bool pseudonymize) {
  const Handle str = stringType(w);
  const Handle type = w.check(H5Tcreate(H5T_COMPOUND, sizeof(EventRow)), H5Tclose, "make a type");
  w.check(H5Tinsert(type.get(), "t_ns", HOFFSET(EventRow, t_ns), H5T_NATIVE_INT64), "make a type");
  w.check(H5Tinsert(type.get(), "kind", HOFFSET(EventRow, kind), str.get()), "make a type");
  w.check(H5Tinsert(type.get(), "code", HOFFSET(EventRow, code), H5T_NATIVE_INT64), "make a type");
  w.check(H5Tinsert(type.get(), "has_code", HOFFSET(EventRow, has_code), H5T_NATIVE_UINT8),
          "make a type");
  w.check(H5Tinsert(type.get(), "text", HOFFSET(EventRow, text), str.get()), "make a type");
  w.check(H5Tinsert(type.get(), "actor", HOFFSET(EventRow, actor), str.get()), "make a type");
  w.check(H5Tinsert(type.get(), "actor_name", HOFFSET(EventRow, actor_name), str.get()),
          "make a type");
  std::vector<EventRow> rows;
  for (const SessionEvent& e : events) {
    // The CSV export's rules: notes are free text, names are names.
    const bool hide_text = pseudonymize && e.kind == EventKind::kNote;
    rows.push_back({e.t_ns, toString(e.kind).data(), e.code.value_or(0),
                    e.code ? std::uint8_t{1} : std::uint8_t{0}, hide_text ? "" : e.text.c_str(),
                    toString(e.actor).data(), pseudonymize ? "" : e.actor_name.c_str()});
  }
  writeTable(w, root, "events", type.get(), rows);
  return rows.size();
}

struct ChangeRow {
  std::int64_t t_ns;
  const char* name;
  const char* old_value;
  const char* new_value;
  const char* actor;
  const char* actor_name;
};

std::uint64_t writeChanges(const Writer& w, hid_t root, const std::vector<ParameterChange>& changes,
                           bool pseudonymize) {
  const Handle str = stringType(w);
  const Handle type = w.check(H5Tcreate(H5T_COMPOUND, sizeof(ChangeRow)), H5Tclose, "make a type");
  w.check(H5Tinsert(type.get(), "t_ns", HOFFSET(ChangeRow, t_ns), H5T_NATIVE_INT64), "make a type");
  w.check(H5Tinsert(type.get(), "name", HOFFSET(ChangeRow, name), str.get()), "make a type");
  w.check(H5Tinsert(type.get(), "old_value", HOFFSET(ChangeRow, old_value), str.get()),
          "make a type");
  w.check(H5Tinsert(type.get(), "new_value", HOFFSET(ChangeRow, new_value), str.get()),
          "make a type");
  w.check(H5Tinsert(type.get(), "actor", HOFFSET(ChangeRow, actor), str.get()), "make a type");
  w.check(H5Tinsert(type.get(), "actor_name", HOFFSET(ChangeRow, actor_name), str.get()),
          "make a type");
  std::vector<ChangeRow> rows;
  for (const ParameterChange& c : changes) {
    rows.push_back({c.t_ns, c.name.c_str(), c.old_value_json.c_str(), c.new_value_json.c_str(),
                    toString(c.actor).data(), pseudonymize ? "" : c.actor_name.c_str()});
  }
  writeTable(w, root, "parameter_changes", type.get(), rows);
  return rows.size();
}

}  // namespace

Hdf5ExportResult exportSessionHdf5(SessionReview& review, std::int64_t session_id,
                                   const Hdf5ExportOptions& options,
                                   const std::filesystem::path& file) {
  const SessionDetails details = review.session(session_id);  // unknown: fails before the file
  (void)chosenChannels(review, session_id, options.channels);
  const Writer w(file);
  // HDF5 prints its error stack to stderr by default; our StoreError says what failed instead.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Hdf5ExportResult result;
  result.permission_warning = createPrivateFile(file);
  {
    const Handle h5 = w.check(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                              H5Fclose, "create the file");
    writeMetadata(w, h5.get(), review, details, options.pseudonymize);
    result.samples = writeChannels(w, h5.get(), review, session_id, options);
    result.events =
        writeEvents(w, h5.get(), review.events(session_id, options.range), options.pseudonymize);
    result.parameter_changes = writeChanges(
        w, h5.get(), review.parameterChanges(session_id, options.range), options.pseudonymize);
    w.check(H5Fflush(h5.get(), H5F_SCOPE_GLOBAL), "write the file");
  }
  return result;
}

}  // namespace hybridarm::core

// The HDF5 row source: reads the tables goby_log_tool --format HDF5 writes (log/hdf5_layout.hpp,
// docs/hdf5.md) and merges them into rows in time order, one sample of each message at most per
// row, samples of different messages at the same _utime_ sharing a row.
#include "log/hdf5_source.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string_view>

#include "common/errors.hpp"
#include "common/number_format.hpp"
#include "jaia_aie/nan.hpp"
#include "log/hdf5_layout.hpp"
#include "log/hdf5_precheck.hpp"

namespace jaia_aie::log {

namespace {

using grid::kNaN;

/// An HDF5 identifier closed by `close` when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// One message's table: its times and the columns it fills.
struct Table {
  std::string group;                 // the resolved group path
  std::vector<std::int64_t> utime;   // µs since the epoch
  std::vector<std::int32_t> scheme;  // empty: no _scheme_ (all rows kept)
  std::vector<std::size_t> columns;  // output column of each value vector
  std::vector<std::vector<double>> values;
  std::size_t cursor = 0;
};

class Hdf5Source final : public RowSource {
 public:
  Hdf5Source(const std::string& path, const Config& config);
  const char* format() const override { return "hdf5"; }
  const std::vector<std::string>& column_names() const override { return names_; }
  const std::vector<std::string>& column_origins() const override { return origins_; }
  const std::vector<std::string>& notes() const override { return notes_; }
  std::int64_t bytes() const override { return bytes_; }
  bool next(std::vector<double>& cells) override;

 private:
  [[noreturn]] void fail(const std::string& dataset, const std::string& what) const {
    throw InputError(file_ + ": " + dataset + ": " + what);
  }
  std::string resolve_group(const std::string& message);
  void read_table(Table& table, const std::vector<std::pair<std::size_t, std::string>>& fields,
                  const std::vector<bool>& required);
  std::size_t dataset_rows(const std::string& dataset) const;
  std::vector<double> read_numbers(const std::string& dataset, bool time) const;
  void skip_other_schemes(Table& table) const;

  std::string file_;
  std::int64_t bytes_ = 0;
  std::unique_ptr<Handle> h5_;
  std::vector<std::string> names_, origins_, notes_;
  std::vector<Table> tables_;
  double declination_deg_ = 0.0;  // added to the heading (non-zero only for the IMU's)
};

Hdf5Source::Hdf5Source(const std::string& path, const Config& config) : file_(path) {
  // Everything is read here. On the way out, whichever way, the file is closed and this thread's
  // HDF5 error stack cleared: libhdf5 keeps one stack per thread, and the records a failed call
  // leaves on a worker thread's stack (Python's batch) hold references libhdf5 cannot release at
  // exit ("HDF5: infinite loop closing library").
  struct Done {
    std::unique_ptr<Handle>& file;
    ~Done() {
      file.reset();
      H5Eclear2(H5E_DEFAULT);
    }
  } done{h5_};
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (probe == nullptr) throw InputError(path + ": cannot open the log: " + std::strerror(errno));
  std::fseek(probe, 0, SEEK_END);
  bytes_ = std::ftell(probe);
  std::fclose(probe);
  const std::int64_t superblock = hdf5::find_superblock(path);
  if (superblock < 0)
    throw InputError(path +
                     ": not an HDF5 file (no HDF5 signature): expected the output of "
                     "goby_log_tool --format HDF5, or a CSV log with another extension");
  hdf5::check_group_addresses(path, superblock);  // addresses libhdf5 would follow unchecked
  hdf5::check_local_heaps(path, superblock);      // damage libhdf5 would read past
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);    // errors are reported here, not printed by HDF5
  h5_ = std::make_unique<Handle>(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!h5_->ok()) throw InputError(path + ": cannot open as HDF5 (damaged or truncated file?)");

  // Columns: time_us first, then every canonical column whose message exists; grouped by
  // message so that each table is read once.
  names_.push_back(kColumns[kTimeUs].name);
  origins_.push_back(std::string("each table's ") + hdf5::kTimeDataset);
  if (config.hdf5.heading == Hdf5Heading::kImu)
    declination_deg_ = config.hdf5.magnetic_declination_deg.value_or(0.0);
  else if (config.hdf5.magnetic_declination_deg)  // a key that would otherwise do nothing
    notes_.push_back(
        "hdf5.magnetic_declination_deg is not used: the NodeStatus heading is "
        "already true (the declination applies with \"hdf5\": {\"heading\": "
        "\"imu\"})");
  std::map<std::string, std::vector<std::pair<std::size_t, std::string>>> fields_of;
  std::map<std::string, std::vector<bool>> required_of;
  std::vector<std::string> message_order;
  for (const auto& [field, default_path] :
       hdf5::default_paths(config.hdf5.heading == Hdf5Heading::kImu)) {
    const std::string name = kColumns[static_cast<std::size_t>(field)].name;
    const auto user = config.hdf5.paths.find(name);
    const std::string path_of_field = user != config.hdf5.paths.end() ? user->second : default_path;
    const std::string message = hdf5::message_of(path_of_field);
    if (message.empty() || message.size() + 1 >= path_of_field.size())
      throw InputError(file_ + ": hdf5.paths." + name + " '" + path_of_field +
                       "': expected \"/<group>/<type>/<field>\"");
    if (fields_of.find(message) == fields_of.end()) message_order.push_back(message);
    fields_of[message].emplace_back(static_cast<std::size_t>(field),
                                    path_of_field.substr(message.size() + 1));
    const bool required = field == kLat || field == kLon || field == kHeading;
    required_of[message].push_back(required || user != config.hdf5.paths.end());
  }
  for (const std::string& message : message_order) {
    Table table;
    table.group = resolve_group(message);
    const auto& required = required_of[message];
    if (table.group.empty()) {
      // No NodeStatus but an IMU table: its heading is the way out.
      const std::string hint =
          message == hdf5::kNodeStatus && !resolve_group(hdf5::kImu).empty()
              ? "; the file has an IMU table: read its magnetic heading with \"hdf5\": "
                "{\"heading\": \"imu\", \"magnetic_declination_deg\": D} (docs/hdf5.md)"
              : "";
      for (std::size_t i = 0; i < required.size(); ++i)
        if (required[i])
          fail(message + "/" + fields_of[message][i].second,
               std::string("missing table: no group '") + message + "' for " +
                   kColumns[fields_of[message][i].first].name + hint);
      // A vehicle's log has no truth table (only fixture files do): no note for its absence.
      if (message != hdf5::kTruth) notes_.push_back("no table " + message);
      continue;
    }
    read_table(table, fields_of[message], required);
    if (!table.columns.empty()) tables_.push_back(std::move(table));
  }
  for (Table& table : tables_) skip_other_schemes(table);
}

// The group of `message` ("/<group>/<type>"): exact, or with a publisher index "<group>;N"
// (the lowest such name) when the configured group has none.
std::string Hdf5Source::resolve_group(const std::string& message) {
  if (H5Lexists(h5_->get(), message.substr(0, message.find('/', 1)).c_str(), H5P_DEFAULT) > 0 &&
      H5Lexists(h5_->get(), message.c_str(), H5P_DEFAULT) > 0)
    return message;
  const std::string group = message.substr(1, message.find('/', 1) - 1);
  const std::string type = message.substr(message.find('/', 1));
  if (group.find(';') != std::string::npos) return "";
  Handle root(H5Gopen2(h5_->get(), "/", H5P_DEFAULT), H5Gclose);
  if (!root.ok()) return "";
  // One pass over the root's links (H5Literate): a call per index re-walks the group's B-tree
  // each time, which on a damaged group declaring many links does not end in reasonable time.
  // Only the names "<group>;..." are kept, and none longer than a group's name can sensibly be
  // (a damaged heap can make every link's name the same long string).
  struct Matches {
    std::string prefix;
    std::vector<std::string> names;
  } matches{group + ";", {}};
  const auto collect = [](hid_t, const char* name, const H5L_info_t*, void* out) noexcept {
    auto& m = *static_cast<Matches*>(out);
    constexpr std::size_t kLongestName = 1024;
    const std::size_t length = ::strnlen(name, kLongestName + 1);
    if (length > kLongestName || std::string_view(name, length).rfind(m.prefix, 0) != 0)
      return herr_t{0};
    try {
      m.names.emplace_back(name, length);
    } catch (...) {  // no exception may cross libhdf5's C frames
      return herr_t{-1};
    }
    return herr_t{0};
  };
  if (H5Literate(root.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &matches) < 0) return "";
  std::vector<std::string> candidates;
  for (const std::string& child : matches.names)
    if (H5Lexists(h5_->get(), ("/" + child + type).c_str(), H5P_DEFAULT) > 0)
      candidates.push_back("/" + child + type);
  std::sort(candidates.begin(), candidates.end());
  if (candidates.size() > 1)
    notes_.push_back(std::to_string(candidates.size()) + " publishers match " + message +
                     ": reading " + candidates.front());
  return candidates.empty() ? "" : candidates.front();
}

const char* type_class_name(H5T_class_t type_class) {
  switch (type_class) {
    case H5T_STRING:
      return "strings";
    case H5T_COMPOUND:
      return "compound values";
    case H5T_ENUM:
      return "enum values";
    case H5T_ARRAY:
      return "arrays";
    case H5T_VLEN:
      return "variable-length values";
    case H5T_OPAQUE:
      return "opaque bytes";
    case H5T_BITFIELD:
      return "bit fields";
    case H5T_REFERENCE:
      return "references";
    default:
      return "values of another type";
  }
}

// The number of rows `dataset` declares, checked before anything is allocated: a 1-D numeric
// dataset whose declared size its stored bytes can hold. Deflate, the strongest filter HDF5
// ships, compresses at most 1032:1, so a dataset declaring more than kMaxCompression times its
// stored bytes is damaged or truncated (or its storage was never written), and reading it would
// cost memory and time set by the declaration, not by the file.
std::size_t Hdf5Source::dataset_rows(const std::string& dataset) const {
  constexpr double kMaxCompression = 1100.0;
  constexpr double kSlackBytes = 4096.0;  // a few rows, whatever the storage (compact layout)
  Handle set(H5Dopen2(h5_->get(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.ok()) fail(dataset, "cannot open the dataset");
  Handle space(H5Dget_space(set.get()), H5Sclose);
  Handle type(H5Dget_type(set.get()), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(type.get());
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT)
    fail(dataset, std::string("expected a 1-D numeric dataset (one number per message), got ") +
                      type_class_name(type_class) + " (rank " + std::to_string(rank) + ")");
  if (rank != 1)
    fail(dataset, "expected a 1-D numeric dataset (one number per message), got rank " +
                      std::to_string(rank));
  // A damaged datatype reads as 0 bytes (the error value): no number has that size.
  if (H5Tget_size(type.get()) == 0) fail(dataset, "a numeric type of 0 bytes: a damaged datatype");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  const double declared_bytes =
      static_cast<double>(n) * static_cast<double>(H5Tget_size(type.get()));
  const double stored_bytes = static_cast<double>(H5Dget_storage_size(set.get()));
  // A compact dataset's rows live in its object header, unfiltered: libhdf5 1.10 copies the
  // declared rows from the stored ones without comparing their sizes, and with none stored
  // from a null pointer (a fuzzed file crashed it so).
  Handle create(H5Dget_create_plist(set.get()), H5Pclose);
  if (create.ok() && H5Pget_layout(create.get()) == H5D_COMPACT && declared_bytes > stored_bytes)
    fail(dataset, "declares " + std::to_string(n) + " rows (" + shortest(declared_bytes) +
                      " bytes) in compact storage that holds " + shortest(stored_bytes) +
                      " bytes: a damaged dataset");
  if (declared_bytes > kMaxCompression * stored_bytes + kSlackBytes)
    fail(dataset, "declares " + std::to_string(n) + " rows (" + shortest(declared_bytes) +
                      " bytes) but the file stores only " + shortest(stored_bytes) +
                      " bytes of it: a damaged or truncated dataset");
  return static_cast<std::size_t>(n);
}

// A 1-D numeric dataset as doubles; missing values (goby's empty values: NaN, or the integer
// type's maximum) become NaN. `time`: the _utime_ (read through int64 to stay exact).
std::vector<double> Hdf5Source::read_numbers(const std::string& dataset, bool time) const {
  const std::size_t rows = dataset_rows(dataset);
  Handle set(H5Dopen2(h5_->get(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.ok()) fail(dataset, "cannot open the dataset");
  Handle type(H5Dget_type(set.get()), H5Tclose);
  const H5T_class_t type_class = H5Tget_class(type.get());
  const hsize_t n = rows;
  std::vector<double> out(rows);
  if (type_class == H5T_INTEGER) {
    std::vector<std::int64_t> raw(static_cast<std::size_t>(n));
    if (n > 0 &&
        H5Dread(set.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0)
      fail(dataset, "cannot read the dataset");
    const bool is_signed = H5Tget_sign(type.get()) == H5T_SGN_2;
    const std::size_t size = H5Tget_size(type.get());
    // goby_log_tool's "empty" value for an unset integer field (hdf5_protobuf_values.h).
    const std::int64_t empty =
        size >= 8   ? std::numeric_limits<std::int64_t>::max()  // uint64 max converts to this
        : is_signed ? (std::int64_t{1} << (8 * size - 1)) - 1
                    : (std::int64_t{1} << (8 * size)) - 1;
    for (std::size_t i = 0; i < raw.size(); ++i)
      out[i] = raw[i] == empty && !time ? kNaN : static_cast<double>(raw[i]);
  } else if (n > 0 &&
             H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    fail(dataset, "cannot read the dataset");
  }
  return out;
}

void Hdf5Source::read_table(Table& table,
                            const std::vector<std::pair<std::size_t, std::string>>& fields,
                            const std::vector<bool>& required) {
  const std::string time_path = table.group + "/" + hdf5::kTimeDataset;
  if (H5Lexists(h5_->get(), time_path.c_str(), H5P_DEFAULT) <= 0)
    fail(time_path, "missing dataset: every message table needs its _utime_");
  // Every dataset's length is checked against the times' before any is read (dataset_rows).
  const std::size_t rows = dataset_rows(time_path);
  auto check_length = [&](const std::string& dataset, std::size_t length) {
    if (length != rows)
      fail(dataset, "mismatched lengths: " + std::to_string(length) + " rows, but " + time_path +
                        " has " + std::to_string(rows));
  };
  const std::string scheme_path = table.group + "/" + hdf5::kSchemeDataset;
  const bool has_scheme = H5Lexists(h5_->get(), scheme_path.c_str(), H5P_DEFAULT) > 0;
  if (has_scheme) check_length(scheme_path, dataset_rows(scheme_path));
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string dataset = table.group + "/" + fields[i].second;
    if (H5Lexists(h5_->get(), dataset.c_str(), H5P_DEFAULT) > 0)
      check_length(dataset, dataset_rows(dataset));
  }
  const std::vector<double> utime = read_numbers(time_path, true);
  table.utime.reserve(utime.size());
  for (std::size_t i = 0; i < utime.size(); ++i) {
    // A float _utime_ must be a time before it is cast (NaN, inf or 1e30 have no int64 value).
    if (!(std::fabs(utime[i]) <= 9.2e18))
      fail(time_path, "row " + std::to_string(i) + ": " + shortest(utime[i]) +
                          " is not a time in microseconds since the epoch");
    table.utime.push_back(static_cast<std::int64_t>(utime[i]));
    if (i > 0 && table.utime[i] < table.utime[i - 1])
      fail(time_path, "times not sorted: row " + std::to_string(i) + " (" +
                          std::to_string(table.utime[i]) + " us) is before row " +
                          std::to_string(i - 1) + " (" + std::to_string(table.utime[i - 1]) +
                          " us)");
  }
  if (has_scheme) {
    const std::vector<double> scheme = read_numbers(scheme_path, true);
    check_length(scheme_path, scheme.size());
    for (std::size_t i = 0; i < scheme.size(); ++i) {
      if (!(std::fabs(scheme[i]) < 2147483648.0))
        fail(scheme_path,
             "row " + std::to_string(i) + ": " + shortest(scheme[i]) + " is not a scheme number");
      table.scheme.push_back(static_cast<std::int32_t>(scheme[i]));
    }
  }
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const auto& [field, relative] = fields[i];
    const std::string dataset = table.group + "/" + relative;
    if (H5Lexists(h5_->get(), dataset.c_str(), H5P_DEFAULT) <= 0) {
      if (required[i]) fail(dataset, std::string("missing dataset for ") + kColumns[field].name);
      notes_.push_back(std::string("no dataset ") + dataset + " (" + kColumns[field].name + ")");
      continue;
    }
    std::vector<double> values = read_numbers(dataset, false);
    check_length(dataset, values.size());
    if (field == kHeading && declination_deg_ != 0.0)  // magnetic -> true (wrapped by the reader)
      for (double& value : values) value += declination_deg_;
    table.columns.push_back(names_.size());
    table.values.push_back(std::move(values));
    names_.push_back(kColumns[field].name);
    origins_.push_back(dataset);
  }
}

void Hdf5Source::skip_other_schemes(Table& table) const {
  while (!table.scheme.empty() && table.cursor < table.utime.size() &&
         table.scheme[table.cursor] != hdf5::kProtobufScheme)
    ++table.cursor;
}

bool Hdf5Source::next(std::vector<double>& cells) {
  std::int64_t t = std::numeric_limits<std::int64_t>::max();
  bool any = false;
  for (const Table& table : tables_)
    if (table.cursor < table.utime.size() && table.utime[table.cursor] <= t) {
      t = table.utime[table.cursor];
      any = true;
    }
  if (!any) return false;
  cells.assign(names_.size(), kNaN);
  cells[0] = static_cast<double>(t);
  for (Table& table : tables_) {
    if (table.cursor >= table.utime.size() || table.utime[table.cursor] != t) continue;
    for (std::size_t c = 0; c < table.columns.size(); ++c)
      cells[table.columns[c]] = table.values[c][table.cursor];
    ++table.cursor;
    skip_other_schemes(table);
  }
  return true;
}

}  // namespace

std::unique_ptr<RowSource> open_hdf5_source(const std::string& path, const Config& config) {
  return std::make_unique<Hdf5Source>(path, config);
}

}  // namespace jaia_aie::log

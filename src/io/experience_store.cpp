#include "arplace/io/experience_store.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/gzip.hpp"
#include "arplace/base/text.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

namespace arplace::io {
namespace {

constexpr std::size_t kColumns = std::size(kExperienceColumns);


bool isName(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

std::string column(std::string_view field, const char* name) {
  if (field.empty()) return name;
  return std::string(field) + "." + name;
}

}  // namespace

void checkExperience(const Experience& row, std::string_view source, std::string_view field) {
  if (!isName(row.grasp))
    throw InvalidInput(source, column(field, "grasp"),
                       "must be a non-empty name of letters, digits, '_', '-', '.', got " + quoteForMessage(row.grasp));
  const std::pair<const char*, double> numbers[] = {{"obj_dx", row.objDx},   {"obj_dpsi", row.objDpsi},
                                                    {"rob_dx", row.robDx},   {"rob_dy", row.robDy},
                                                    {"rob_dpsi", row.robDpsi}, {"duration_s", row.durationS}};
  for (const auto& [name, v] : numbers)
    if (!std::isfinite(v)) throw InvalidInput(source, column(field, name), "not a finite number: " + shortestDecimal(v));
  for (const auto& [name, v] : {std::pair<const char*, double>{"obj_dpsi", row.objDpsi}, {"rob_dpsi", row.robDpsi}})
    if (!(v > -kPi && v <= kPi))
      throw InvalidInput(source, column(field, name),
                         "angle must be normalised to (-pi, pi] rad, got " + shortestDecimal(v));
  if (row.durationS < 0.0)
    throw InvalidInput(source, column(field, "duration_s"), "must be >= 0 s, got " + shortestDecimal(row.durationS));
  if (row.outcome == Outcome::Success) {
    if (!row.reason.empty())
      throw InvalidInput(source, column(field, "reason"), "must be empty for a success, got " + quoteForMessage(row.reason));
  } else if (!isName(row.reason)) {
    throw InvalidInput(source, column(field, "reason"),
                       "a " + std::string(toString(row.outcome)) +
                           " needs a reason (a name of letters, digits, '_', '-', '.'), got " + quoteForMessage(row.reason));
  }
}

// ---------------------------------------------------------------------------------------------
// SQLite

namespace {

// PRAGMA application_id of the stores ARPlace makes ("ARPL"), and PRAGMA user_version, the version
// of their schema. Stores made before both existed have 0 and 0 and are recognised by their table.
constexpr std::int64_t kApplicationId = 0x4152504C;
constexpr std::int64_t kSchemaVersion = 1;

// The SQL type of each of kExperienceColumns, and whether it is part of the row's key.
constexpr const char* kColumnTypes[kColumns] = {"TEXT", "TEXT", "REAL", "REAL", "REAL",    "REAL",
                                                "REAL", "TEXT", "TEXT", "INTEGER", "REAL"};
constexpr bool kKeyColumn[kColumns] = {true, true, true, true, true, true, true, false, false, true, false};

// STRICT tables (SQLite >= 3.37) refuse a value of the wrong type on insert, from any program.
std::string createTableSql() {
  std::string sql = "CREATE TABLE experiences (";
  std::string key;
  for (std::size_t i = 0; i < kColumns; ++i) {
    sql += std::string(kExperienceColumns[i]) + " " + kColumnTypes[i] + " NOT NULL, ";
    if (kKeyColumn[i]) key += std::string(key.empty() ? "" : ", ") + kExperienceColumns[i];
  }
  sql += "UNIQUE (" + key + "))";
  if (sqlite3_libversion_number() >= 3037000) sql += " STRICT";
  return sql;
}

// "file:" URI of `path` for sqlite3_open_v2 with SQLITE_OPEN_URI: every byte but the unreserved
// ones and '/' percent-encoded.
std::string fileUri(const std::filesystem::path& path, std::string_view query) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string uri = "file:";
  for (const char c : path.string()) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) != 0 || c == '/' || c == '.' || c == '_' || c == '-' || c == '~') {
      uri += c;
    } else {
      uri += '%';
      uri += kHex[u >> 4];
      uri += kHex[u & 15];
    }
  }
  return uri + "?" + std::string(query);
}

std::string describeValue(sqlite3_stmt* stmt, int i) {
  switch (sqlite3_column_type(stmt, i)) {
    case SQLITE_INTEGER: return "INTEGER " + std::to_string(sqlite3_column_int64(stmt, i));
    case SQLITE_FLOAT: return "REAL " + shortestDecimal(sqlite3_column_double(stmt, i));
    case SQLITE_TEXT: {
      const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(stmt, i));
      return "TEXT " + quoteForMessage(std::string_view(t, static_cast<std::size_t>(sqlite3_column_bytes(stmt, i))));
    }
    case SQLITE_BLOB: return "a BLOB of " + std::to_string(sqlite3_column_bytes(stmt, i)) + " bytes";
    default: return "NULL";
  }
}

// The columns of one row of a SELECT of the experiences table (column 0 the rowid, column 1 + j
// kExperienceColumns[j]), each refused unless it has the column's storage class: SQLite keeps
// whatever another program inserts ('abc' or 1.5 in any column of a table that is not STRICT),
// and its conversions would turn 'abc' into 0 and 1.5 into 1.
class StoredRow {
 public:
  StoredRow(sqlite3_stmt* stmt, const std::string& source)
      : stmt_(stmt), source_(source), field_("experiences[rowid=" + std::to_string(sqlite3_column_int64(stmt, 0)) + "]") {}

  std::string text(std::size_t column) const {
    const int i = expect(column, SQLITE_TEXT);
    const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, i));
    return std::string(t, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)));
  }
  double real(std::size_t column) const { return sqlite3_column_double(stmt_, expect(column, SQLITE_FLOAT)); }
  std::int64_t integer(std::size_t column) const { return sqlite3_column_int64(stmt_, expect(column, SQLITE_INTEGER)); }

  [[noreturn]] void fail(std::size_t column, const std::string& problem) const {
    throw InvalidInput(source_, field_ + "." + kExperienceColumns[column], problem);
  }
  const std::string& field() const { return field_; }

 private:
  int expect(std::size_t column, int type) const {
    const int i = static_cast<int>(column) + 1;
    if (sqlite3_column_type(stmt_, i) != type) fail(column, std::string("expected ") + kColumnTypes[column] + ", got " + describeValue(stmt_, i));
    return i;
  }

  sqlite3_stmt* stmt_;
  const std::string& source_;
  std::string field_;
};

}  // namespace

struct ExperienceStore::Impl {
  std::filesystem::path path;
  StoreAccess access = StoreAccess::ReadWrite;
  long maxReadRows = kMaxExperienceRows;
  sqlite3* db = nullptr;
  bool writable = false;  // db is a read-write connection (opened by the first insert)
  sqlite3_stmt* insert = nullptr;
  sqlite3_stmt* contains = nullptr;

  ~Impl() { close(); }

  void close() {
    sqlite3_finalize(insert);
    sqlite3_finalize(contains);
    insert = contains = nullptr;
    if (db != nullptr) sqlite3_close(db);
    db = nullptr;
  }

  [[noreturn]] void fail(const std::string& what) const {
    const std::string detail = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    throw InvalidInput(path.string(), "", what + ": " + detail);
  }

  [[noreturn]] void refuse(const std::string& problem) const {
    throw InvalidInput(path.string(), "", "not an experience store: " + problem);
  }

  void exec(const char* sql, const char* what) const {
    char* message = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &message) != SQLITE_OK) {
      const std::string detail = message != nullptr ? message : sqlite3_errmsg(db);
      sqlite3_free(message);
      throw InvalidInput(path.string(), "", std::string(what) + ": " + detail);
    }
  }

  sqlite3_stmt* prepare(const char* sql) const {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db, sql, -1, &stmt, nullptr) != SQLITE_OK) fail("cannot prepare a statement");
    return stmt;
  }

  // Replaces the connection by one to `filename` (a path, or a URI with SQLITE_OPEN_URI).
  void open(const std::string& filename, int flags) {
    close();
    writable = false;
    if (sqlite3_open_v2(filename.c_str(), &db, flags, nullptr) != SQLITE_OK) fail("cannot open the experience store");
    sqlite3_busy_timeout(db, 60000);
    sqlite3_extended_result_codes(db, 1);
  }

  // The first read of the file: its application_id. Returns the SQLite result code.
  int readApplicationId(std::int64_t& id) const {
    sqlite3_stmt* stmt = nullptr;
    int rc = sqlite3_prepare_v2(db, "PRAGMA application_id", -1, &stmt, nullptr);
    if (rc == SQLITE_OK) rc = sqlite3_step(stmt);
    if (rc == SQLITE_ROW) {
      id = sqlite3_column_int64(stmt, 0);
      rc = SQLITE_OK;
    }
    sqlite3_finalize(stmt);
    return rc;
  }

  std::int64_t queryInt(const char* sql) const {
    sqlite3_stmt* stmt = prepare(sql);
    const int rc = sqlite3_step(stmt);
    const std::int64_t v = rc == SQLITE_ROW ? sqlite3_column_int64(stmt, 0) : 0;
    sqlite3_finalize(stmt);
    if (rc != SQLITE_ROW) fail("cannot read");
    return v;
  }

  static void create(const std::filesystem::path& path);
  void openForReading();
  void checkSchema(std::int64_t applicationId) const;
  void checkIntact() const;
  void makeWritable();

  // Binds the key columns (1..7 = grasp .. rob_dpsi, 8 = sim_seed).
  static void bindKey(sqlite3_stmt* stmt, const Experience& e, int seedIndex) {
    sqlite3_bind_text(stmt, 1, e.grasp.data(), static_cast<int>(e.grasp.size()), SQLITE_TRANSIENT);
    const std::string_view arm = toString(e.arm);
    sqlite3_bind_text(stmt, 2, arm.data(), static_cast<int>(arm.size()), SQLITE_STATIC);
    // + 0.0 turns -0.0 into +0.0, which is what SQLite would store anyway.
    sqlite3_bind_double(stmt, 3, e.objDx + 0.0);
    sqlite3_bind_double(stmt, 4, e.objDpsi + 0.0);
    sqlite3_bind_double(stmt, 5, e.robDx + 0.0);
    sqlite3_bind_double(stmt, 6, e.robDy + 0.0);
    sqlite3_bind_double(stmt, 7, e.robDpsi + 0.0);
    sqlite3_bind_int64(stmt, seedIndex, static_cast<sqlite3_int64>(e.simSeed));
  }
};

namespace {

void removeDatabaseFiles(const std::string& file) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) ::unlink((file + suffix).c_str());
}

}  // namespace

// Creates a new, empty store at `path`, which did not exist: made under a temporary name in the
// same directory and then linked to `path`, so that `path` never names a half-made store and a
// store another process created meanwhile is kept, not replaced.
void ExperienceStore::Impl::create(const std::filesystem::path& path) {
  const std::string temp = temporaryPathBeside(path);
  try {
    Impl maker;
    maker.path = path;
    maker.open(temp, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    maker.exec("PRAGMA journal_mode=WAL", "cannot create the experience store");
    maker.exec("BEGIN IMMEDIATE", "cannot create the experience store");
    maker.exec(createTableSql().c_str(), "cannot create table experiences");
    maker.exec(("PRAGMA application_id=" + std::to_string(kApplicationId)).c_str(), "cannot mark the store");
    maker.exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str(), "cannot mark the store");
    maker.exec("COMMIT", "cannot create the experience store");
  } catch (...) {  // the connection is closed here (WAL checkpointed and removed)
    removeDatabaseFiles(temp);
    throw;
  }
  int linked = ::link(temp.c_str(), path.c_str());
  int error = errno;
  if (linked != 0 && error != EEXIST) {  // file systems without hard links
    linked = ::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, path.c_str(), RENAME_NOREPLACE);
    error = errno;
  }
  removeDatabaseFiles(temp);
  if (linked != 0 && error != EEXIST)  // EEXIST: another process made the store first; use it
    throw InvalidInput(path.string(), "", std::string("cannot create the experience store: ") + std::strerror(error));
  syncDirectoryOf(path);
}

void ExperienceStore::Impl::openForReading() {
  open(path.string(), SQLITE_OPEN_READONLY);
  std::int64_t applicationId = 0;
  int rc = readApplicationId(applicationId);
  if (rc == SQLITE_READONLY_DIRECTORY || rc == SQLITE_CANTOPEN) {
    // A WAL-mode store in a directory this process cannot write: SQLite cannot create the -shm
    // file it reads the WAL with. Without committed rows in a -wal file the main file is the whole
    // store and is read as immutable (no locks, no -shm); with them, reading is not possible here.
    std::error_code ec;
    const std::string wal = path.string() + "-wal";
    const std::uintmax_t walBytes = std::filesystem::file_size(wal, ec);
    if (!ec && walBytes > 0)
      throw InvalidInput(path.string(), "",
                         "cannot read this WAL-mode store here: the directory is not writable, and SQLite needs to create " +
                             path.string() + "-shm to read the " + std::to_string(walBytes) + " bytes of committed rows in " +
                             wal + "; make the directory writable, or copy the store with its -wal file elsewhere");
    open(fileUri(path, "mode=ro&immutable=1"), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
    rc = readApplicationId(applicationId);
  }
  if (rc == SQLITE_NOTADB) refuse("not an SQLite database");
  if (rc != SQLITE_OK) fail("cannot read the experience store");
  checkSchema(applicationId);
  checkIntact();
}

// A damaged file can read as fewer rows than it holds, with no error: the ordered scan and COUNT(*)
// run along the key's index, which skips a table page that does not load and misses table rows an
// index that disagrees with its table lacks (PRAGMA quick_check finds the first, not the second).
// PRAGMA integrity_check finds both before anything is read: 42-46 ms (quick_check 20-22 ms) for
// the 44,352 rows of data/side_right.csv.gz imported into a store (sqlite3 with .timer on).
void ExperienceStore::Impl::checkIntact() const {
  sqlite3_stmt* check = prepare("PRAGMA integrity_check(1)");
  const int rc = sqlite3_step(check);
  const auto* text = rc == SQLITE_ROW ? reinterpret_cast<const char*>(sqlite3_column_text(check, 0)) : nullptr;
  std::string verdict = text != nullptr ? text : sqlite3_errmsg(db);
  sqlite3_finalize(check);
  std::replace(verdict.begin(), verdict.end(), '\n', ' ');  // one line on stderr
  if (verdict != "ok") throw InvalidInput(path.string(), "", "a damaged SQLite database (integrity_check: " + verdict + ")");
}

void ExperienceStore::Impl::checkSchema(std::int64_t applicationId) const {
  if (applicationId != 0 && applicationId != kApplicationId)
    refuse("an SQLite database of another program (application_id " + std::to_string(applicationId) + ")");
  const std::int64_t version = queryInt("PRAGMA user_version");
  if (applicationId == kApplicationId && version > kSchemaVersion)
    throw InvalidInput(path.string(), "", "an experience store of format version " + std::to_string(version) +
                                              ", newer than this program reads (" + std::to_string(kSchemaVersion) + ")");
  // Exactly our columns, with their types and NOT NULL.
  sqlite3_stmt* info = prepare("SELECT name, type, \"notnull\" FROM pragma_table_info('experiences')");
  std::string found;
  std::size_t n = 0;
  bool ok = true;
  while (sqlite3_step(info) == SQLITE_ROW) {
    const auto* name = reinterpret_cast<const char*>(sqlite3_column_text(info, 0));
    const auto* type = reinterpret_cast<const char*>(sqlite3_column_text(info, 1));
    const std::string column = std::string(name != nullptr ? name : "") + " " + (type != nullptr ? type : "");
    found += (found.empty() ? "" : ", ") + column;
    ok = ok && n < kColumns && column == std::string(kExperienceColumns[n]) + " " + kColumnTypes[n] &&
         sqlite3_column_int(info, 2) == 1;
    ++n;
  }
  sqlite3_finalize(info);
  if (n == 0) refuse("an SQLite database without the table experiences");
  if (!ok || n != kColumns) {
    std::string expected;
    for (std::size_t i = 0; i < kColumns; ++i)
      expected += std::string(i > 0 ? ", " : "") + kExperienceColumns[i] + " " + kColumnTypes[i];
    throw InvalidInput(path.string(), "experiences",
                       "table has columns (" + found + "), expected (" + expected + "), all NOT NULL (docs/design.md §5)");
  }
  // A unique index over exactly the key columns: without it, rows would be stored twice.
  std::vector<std::string> key;
  for (std::size_t i = 0; i < kColumns; ++i)
    if (kKeyColumn[i]) key.emplace_back(kExperienceColumns[i]);
  std::sort(key.begin(), key.end());
  sqlite3_stmt* indexes = prepare(
      "SELECT group_concat(c.name) FROM pragma_index_list('experiences') AS i, pragma_index_info(i.name) AS c"
      " WHERE i.\"unique\" = 1 AND i.partial = 0 GROUP BY i.name");
  bool unique = false;
  while (!unique && sqlite3_step(indexes) == SQLITE_ROW) {
    const auto* names = reinterpret_cast<const char*>(sqlite3_column_text(indexes, 0));
    std::vector<std::string> columns;
    std::string_view rest = names != nullptr ? names : "";
    while (!rest.empty()) {
      const std::size_t comma = std::min(rest.find(','), rest.size());
      columns.emplace_back(rest.substr(0, comma));
      rest.remove_prefix(std::min(comma + 1, rest.size()));
    }
    std::sort(columns.begin(), columns.end());
    unique = columns == key;
  }
  sqlite3_finalize(indexes);
  if (!unique) throw InvalidInput(path.string(), "experiences", "table has no UNIQUE constraint over the key columns (docs/design.md §5)");
}

void ExperienceStore::Impl::makeWritable() {
  if (writable) return;
  if (access == StoreAccess::Read) throw PreconditionError(path.string() + ": experience store opened for reading only");
  open(path.string(), SQLITE_OPEN_READWRITE);  // never SQLITE_OPEN_CREATE: the file is a store
  std::int64_t applicationId = 0;
  if (readApplicationId(applicationId) != SQLITE_OK) fail("cannot open the experience store for writing");
  checkSchema(applicationId);  // the same file as when it was opened for reading
  exec("PRAGMA journal_mode=WAL", "cannot open the experience store for writing");
  exec("PRAGMA synchronous=NORMAL", "cannot set synchronous mode");
  writable = true;
  insert = prepare(
      "INSERT OR IGNORE INTO experiences (grasp, arm, obj_dx, obj_dpsi, rob_dx, rob_dy, rob_dpsi, sim_seed,"
      " outcome, reason, duration_s) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
}

ExperienceStore::ExperienceStore(const std::filesystem::path& path, StoreAccess access, long maxReadRows)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->access = access;
  ARPLACE_REQUIRE(maxReadRows >= 0, "maxReadRows must not be negative");
  impl_->maxReadRows = maxReadRows;
  if (path.empty()) throw InvalidInput("", "store", "empty path");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int error = errno;
    if (error != ENOENT) throw InvalidInput(path.string(), "", std::string("cannot open the experience store: ") + std::strerror(error));
    if (access == StoreAccess::Read) throw InvalidInput(path.string(), "", "no such experience store");
    Impl::create(path);
    if (::stat(path.c_str(), &st) != 0)
      throw InvalidInput(path.string(), "", std::string("cannot open the experience store: ") + std::strerror(errno));
  }
  // Checked here, since SQLite would block on a FIFO and take an empty file for an empty database.
  if (!S_ISREG(st.st_mode)) impl_->refuse("not a regular file");
  if (st.st_size == 0) impl_->refuse("an empty file (0 bytes; remove it to start a new store there)");
  impl_->openForReading();
}

ExperienceStore::~ExperienceStore() = default;
ExperienceStore::ExperienceStore(ExperienceStore&&) noexcept = default;
ExperienceStore& ExperienceStore::operator=(ExperienceStore&&) noexcept = default;

const std::filesystem::path& ExperienceStore::path() const { return impl_->path; }

int ExperienceStore::insert(const std::vector<Experience>& batch) {
  for (std::size_t i = 0; i < batch.size(); ++i)
    checkExperience(batch[i], impl_->path.string(), "batch[" + std::to_string(i) + "]");
  if (batch.empty()) return 0;
  impl_->makeWritable();
  // IMMEDIATE: take the write lock now (waiting up to the busy timeout for other writers).
  impl_->exec("BEGIN IMMEDIATE", "cannot begin a transaction");
  int added = 0;
  try {
    sqlite3_stmt* stmt = impl_->insert;
    for (const Experience& e : batch) {
      sqlite3_reset(stmt);
      Impl::bindKey(stmt, e, 8);
      const std::string_view outcome = toString(e.outcome);
      sqlite3_bind_text(stmt, 9, outcome.data(), static_cast<int>(outcome.size()), SQLITE_STATIC);
      sqlite3_bind_text(stmt, 10, e.reason.data(), static_cast<int>(e.reason.size()), SQLITE_TRANSIENT);
      sqlite3_bind_double(stmt, 11, e.durationS + 0.0);
      if (sqlite3_step(stmt) != SQLITE_DONE) impl_->fail("cannot insert a row");
      added += sqlite3_changes(impl_->db);
    }
    sqlite3_reset(stmt);
    impl_->exec("COMMIT", "cannot commit");
  } catch (...) {
    sqlite3_reset(impl_->insert);
    sqlite3_exec(impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return added;
}

bool ExperienceStore::contains(const Experience& key) const {
  if (impl_->contains == nullptr)
    impl_->contains = impl_->prepare(
        "SELECT 1 FROM experiences WHERE grasp = ?1 AND arm = ?2 AND obj_dx = ?3 AND obj_dpsi = ?4 AND rob_dx = ?5"
        " AND rob_dy = ?6 AND rob_dpsi = ?7 AND sim_seed = ?8 LIMIT 1");
  sqlite3_stmt* stmt = impl_->contains;
  sqlite3_reset(stmt);
  Impl::bindKey(stmt, key, 8);
  const int rc = sqlite3_step(stmt);
  sqlite3_reset(stmt);
  if (rc == SQLITE_ROW) return true;
  if (rc != SQLITE_DONE) impl_->fail("cannot query");
  return false;
}

std::vector<Experience> ExperienceStore::read(const std::string& grasp, std::optional<Arm> arm) const {
  const std::string where = " FROM experiences WHERE (?1 = '' OR grasp = ?1) AND (?2 IS NULL OR arm = ?2)";
  const auto bind = [&](sqlite3_stmt* stmt) {
    sqlite3_bind_text(stmt, 1, grasp.data(), static_cast<int>(grasp.size()), SQLITE_TRANSIENT);
    if (arm) {
      const std::string_view a = toString(*arm);
      sqlite3_bind_text(stmt, 2, a.data(), static_cast<int>(a.size()), SQLITE_STATIC);
    } else {
      sqlite3_bind_null(stmt, 2);
    }
  };
  const std::string source = impl_->path.string();
  {
    std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> counting(impl_->prepare(("SELECT COUNT(*)" + where).c_str()),
                                                                   sqlite3_finalize);
    bind(counting.get());
    if (sqlite3_step(counting.get()) != SQLITE_ROW) impl_->fail("cannot count the rows");
    const long rows = static_cast<long>(sqlite3_column_int64(counting.get(), 0));
    if (rows > impl_->maxReadRows)
      throw InvalidInput(source, "",
                         std::to_string(rows) + " rows" + (grasp.empty() ? "" : " of grasp '" + grasp + "'") +
                             (arm ? std::string(" and arm ") + std::string(toString(*arm)) : std::string()) +
                             ", more than the limit of " + std::to_string(impl_->maxReadRows) +
                             " read at once (split the store by grasp and arm, or export part of it)");
  }
  sqlite3_stmt* stmt = impl_->prepare(
      ("SELECT rowid, grasp, arm, obj_dx, obj_dpsi, rob_dx, rob_dy, rob_dpsi, outcome, reason, sim_seed, duration_s" +
       where + " ORDER BY grasp, arm, obj_dx, obj_dpsi, rob_dx, rob_dy, rob_dpsi, sim_seed")
          .c_str());
  std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> guard(stmt, sqlite3_finalize);
  bind(stmt);
  std::vector<Experience> rows;
  int rc;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    const StoredRow row(stmt, source);
    Experience e;
    e.grasp = row.text(0);
    const std::string armName = row.text(1);
    const std::optional<Arm> a = armFromString(armName);
    if (!a) row.fail(1, "unknown arm " + quoteForMessage(armName));
    e.arm = *a;
    e.objDx = row.real(2);
    e.objDpsi = row.real(3);
    e.robDx = row.real(4);
    e.robDy = row.real(5);
    e.robDpsi = row.real(6);
    const std::string outcome = row.text(7);
    const std::optional<Outcome> o = outcomeFromString(outcome);
    if (!o) row.fail(7, "unknown outcome " + quoteForMessage(outcome));
    e.outcome = *o;
    e.reason = row.text(8);
    e.simSeed = static_cast<std::uint64_t>(row.integer(9));
    e.durationS = row.real(10);
    checkExperience(e, source, row.field());
    rows.push_back(std::move(e));
  }
  if (rc != SQLITE_DONE) impl_->fail("cannot read");
  return rows;
}

long ExperienceStore::count() const { return static_cast<long>(impl_->queryInt("SELECT COUNT(*) FROM experiences")); }

// ---------------------------------------------------------------------------------------------
// CSV

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

class CsvLine {
 public:
  CsvLine(std::string_view source, std::size_t line) : source_(source), line_(line) {}

  [[noreturn]] void fail(std::size_t col, const std::string& problem) const {
    const std::string where = "line " + std::to_string(line_) + ", column " + std::to_string(col + 1) +
                              (col < kColumns ? std::string(" (") + kExperienceColumns[col] + ")" : "");
    throw InvalidInput(source_, where, problem);
  }

  double number(std::string_view t, std::size_t col) const {
    double v = 0.0;
    std::string_view s = t;
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ptr != s.data() + s.size() || (res.ec != std::errc() && res.ec != std::errc::result_out_of_range))
      fail(col, "expected a number, got " + quoteForMessage(t));
    if (res.ec == std::errc::result_out_of_range || !std::isfinite(v)) fail(col, "not a finite number: " + quoteForMessage(t));
    return v;
  }

  std::uint64_t seed(std::string_view t, std::size_t col) const {
    std::uint64_t v = 0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || res.ptr != t.data() + t.size() || res.ec != std::errc())
      fail(col, "expected an unsigned 64-bit integer, got " + quoteForMessage(t));
    return v;
  }

  std::string_view source() const { return source_; }
  std::size_t line() const { return line_; }

 private:
  std::string_view source_;
  std::size_t line_;
};

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}


// Parses CSV text fed in pieces of any size, line by line, holding only an unfinished line (at
// most limits.maxLineBytes) and the rows.
class CsvParser {
 public:
  CsvParser(std::string_view source, const CsvLimits& limits) : source_(source), limits_(limits) {}

  void feed(std::string_view piece) {
    bytes_ += piece.size();
    if (bytes_ > limits_.maxBytes)
      throw InvalidInput(source_, "", "more than " + std::to_string(limits_.maxBytes) + " bytes (the size limit)");
    while (!piece.empty()) {
      const std::size_t end = piece.find('\n');
      const std::string_view part = piece.substr(0, end);
      if (partial_.size() + part.size() > limits_.maxLineBytes) failLongLine();
      if (end == std::string_view::npos) {
        partial_.append(part);
        return;
      }
      if (partial_.empty()) {
        line(part);
      } else {
        partial_.append(part);
        line(partial_);
        partial_.clear();
      }
      piece.remove_prefix(end + 1);
    }
  }

  std::vector<Experience> finish() {
    if (!partial_.empty()) line(partial_);  // the last line, without a line break
    partial_.clear();
    if (!headerSeen_) throw InvalidInput(source_, "line 1", "empty file: expected a header line");
    return std::move(rows_);
  }

 private:
  [[noreturn]] void failLongLine() const {
    throw InvalidInput(source_, "line " + std::to_string(lineNo_ + 1),
                       "longer than " + std::to_string(limits_.maxLineBytes) + " bytes (the line length limit)");
  }

  void line(std::string_view raw) {
    ++lineNo_;
    if (lineNo_ > limits_.maxLines)
      throw InvalidInput(source_, "line " + std::to_string(lineNo_),
                         "more than " + std::to_string(limits_.maxLines) + " lines (the limit of lines per file)");
    if (lineNo_ == 1 && raw.substr(0, 3) == "\xEF\xBB\xBF") raw.remove_prefix(3);  // UTF-8 byte order mark
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    const CsvLine line(source_, lineNo_);
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(raw[i]);
      if (c == '"' || c == '\r' || c == 0 || c == 0x7f || (c < 0x20 && c != '\t'))
        throw InvalidInput(source_, "line " + std::to_string(lineNo_) + ", character " + std::to_string(i + 1),
                           "quotes and control characters are not allowed");
    }
    if (trim(raw).empty()) return;
    const std::vector<std::string_view> fields = splitFields(raw);
    if (!headerSeen_) {
      header(fields, raw);
      return;
    }
    rows_.push_back(row(fields, line));
  }

  void header(const std::vector<std::string_view>& fields, std::string_view raw) {
    bool ok = fields.size() == kColumns;
    for (std::size_t i = 0; ok && i < kColumns; ++i) ok = fields[i] == kExperienceColumns[i];
    if (!ok) {
      std::string expected;
      for (const char* c : kExperienceColumns) {
        if (!expected.empty()) expected += ',';
        expected += c;
      }
      throw InvalidInput(source_, "line " + std::to_string(lineNo_),
                         "expected the header '" + expected + "', got " + quoteForMessage(trim(raw)));
    }
    headerSeen_ = true;
  }

  static Experience row(const std::vector<std::string_view>& fields, const CsvLine& line) {
    if (fields.size() != kColumns)
      line.fail(std::min(fields.size(), kColumns),
                "expected " + std::to_string(kColumns) + " fields, got " + std::to_string(fields.size()));
    Experience e;
    e.grasp = std::string(fields[0]);
    const std::optional<Arm> arm = armFromString(fields[1]);
    if (!arm) line.fail(1, "unknown arm " + quoteForMessage(fields[1]) + " (expected right or left)");
    e.arm = *arm;
    e.objDx = line.number(fields[2], 2);
    e.objDpsi = line.number(fields[3], 3);
    e.robDx = line.number(fields[4], 4);
    e.robDy = line.number(fields[5], 5);
    e.robDpsi = line.number(fields[6], 6);
    const std::optional<Outcome> outcome = outcomeFromString(fields[7]);
    if (!outcome) line.fail(7, "unknown outcome " + quoteForMessage(fields[7]) + " (expected success, failure or unreachable)");
    e.outcome = *outcome;
    e.reason = std::string(fields[8]);
    e.simSeed = line.seed(fields[9], 9);
    e.durationS = line.number(fields[10], 10);
    try {
      checkExperience(e, "", "");
    } catch (const InvalidInput& error) {
      // Re-issue with the line and column of the offending field.
      const std::string message = error.what();
      std::size_t col = kColumns;
      for (std::size_t i = 0; i < kColumns; ++i) {
        const std::string prefix = std::string(kExperienceColumns[i]) + ": ";
        if (message.rfind(prefix, 0) == 0) col = i;
      }
      const std::string problem = col < kColumns ? message.substr(std::string(kExperienceColumns[col]).size() + 2) : message;
      line.fail(col, problem);
    }
    return e;
  }

  std::string_view source_;
  CsvLimits limits_;
  std::uint64_t bytes_ = 0;
  std::size_t lineNo_ = 0;
  bool headerSeen_ = false;
  std::string partial_;
  std::vector<Experience> rows_;
};

// A regular file open for reading (a FIFO or a device is refused before it can block or stream
// forever), no larger than `maxBytes`.
class InputFile {
 public:
  InputFile(const std::filesystem::path& path, std::uint64_t maxBytes) : source_(path.string()) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) fail(errno);
    struct stat st {};
    if (::fstat(fd_, &st) != 0) fail(errno);
    if (!S_ISREG(st.st_mode)) throw InvalidInput(source_, "", "not a regular file");
    if (static_cast<std::uint64_t>(st.st_size) > maxBytes)
      throw InvalidInput(source_, "", "a file of " + std::to_string(st.st_size) + " bytes, more than " +
                                          std::to_string(maxBytes) + " (the size limit)");
  }
  ~InputFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // Up to `size` bytes into `buffer`; 0 at the end.
  std::size_t read(char* buffer, std::size_t size) {
    while (true) {
      const ssize_t n = ::read(fd_, buffer, size);
      if (n >= 0) return static_cast<std::size_t>(n);
      if (errno != EINTR) fail(errno);
    }
  }

 private:
  [[noreturn]] void fail(int error) const {
    throw InvalidInput(source_, "", std::string("cannot read: ") + std::strerror(error));
  }

  std::string source_;
  int fd_ = -1;
};

}  // namespace

std::vector<Experience> parseExperienceCsv(std::string_view text, std::string_view source, const CsvLimits& limits) {
  CsvParser parser(source, limits);
  parser.feed(text);
  return parser.finish();
}

std::vector<Experience> readExperienceCsv(const std::filesystem::path& path, const CsvLimits& limits) {
  const std::string source = path.string();
  InputFile file(path, limits.maxBytes);
  CsvParser parser(source, limits);
  const auto read = [&](char* buffer, std::size_t size) { return file.read(buffer, size); };
  if (hasGzipSuffix(source)) {
    gzipDecompress(read, [&](std::string_view piece) { parser.feed(piece); }, source, limits.maxBytes);
  } else {
    char buffer[1 << 16];
    while (const std::size_t n = read(buffer, sizeof buffer)) parser.feed(std::string_view(buffer, n));
  }
  return parser.finish();
}

bool isExperienceCsvPath(const std::filesystem::path& path) {
  const std::string name = lowercase(path.filename().string());
  const auto endsWith = [&](std::string_view tail) {
    return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return endsWith(".csv") || endsWith(".csv.gz");
}

std::vector<Experience> readExperience(const std::filesystem::path& path, const std::string& grasp,
                                       std::optional<Arm> arm, std::string_view field) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InvalidInput(path.string(), field, "no such file (an SQLite experience store, a .csv or a .csv.gz file)");
  if (isExperienceCsvPath(path)) return readExperienceCsv(path);
  const ExperienceStore store(path, StoreAccess::Read);
  return store.read(grasp, arm);
}

std::string formatExperienceCsv(const std::vector<Experience>& rows) {
  std::string out;
  for (std::size_t i = 0; i < kColumns; ++i) {
    if (i > 0) out += ',';
    out += kExperienceColumns[i];
  }
  out += '\n';
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Experience& e = rows[i];
    checkExperience(e, "", "rows[" + std::to_string(i) + "]");
    out += e.grasp;
    out += ',';
    out += toString(e.arm);
    for (double v : {e.objDx, e.objDpsi, e.robDx, e.robDy, e.robDpsi}) {
      out += ',';
      out += shortestDecimal(v);
    }
    out += ',';
    out += toString(e.outcome);
    out += ',';
    out += e.reason;
    out += ',';
    out += std::to_string(e.simSeed);
    out += ',';
    out += shortestDecimal(e.durationS);
    out += '\n';
  }
  return out;
}

void writeExperienceCsv(const std::vector<Experience>& rows, const std::filesystem::path& path) {
  for (std::size_t i = 0; i < rows.size(); ++i) checkExperience(rows[i], path.string(), "rows[" + std::to_string(i) + "]");
  const std::string text = formatExperienceCsv(rows);
  writeFileAtomically(path, hasGzipSuffix(path.string()) ? gzipCompress(text) : text);
}

}  // namespace arplace::io

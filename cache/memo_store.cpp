#include "cache/memo_store.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <system_error>
#include <thread>
#include <tuple>
#include <utility>

#include "cache/content_hash.hpp"

namespace pipegrasp::cache {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kKinds = 3;
constexpr std::size_t kMaxReportedConflicts = 100;

std::size_t slot(RecordKind kind) { return static_cast<std::size_t>(kind); }
constexpr std::array<RecordKind, kKinds> kAllKinds = {RecordKind::grasp_evaluation, RecordKind::deformation,
                                                      RecordKind::certified_result};

// Table and index-column name per kind, and the schema version that added the table. They are
// identifiers fixed at compile time, the only text ever spliced into SQL; every value is bound.
struct KindNames {
  const char* table;
  const char* index_column;
  int since_version;
};
constexpr std::array<KindNames, kKinds> kNames = {{{"grasp_evaluations", "grasp_index", 1},
                                                   {"deformations", "position_index", 1},
                                                   {"certified_results", "search_index", 2}}};

// The schema of version kSchemaVersion exactly as created, which is also how SQLite keeps it in
// sqlite_schema; verify() and open() compare against this text.
struct SchemaObject {
  const char* type;
  const char* name;
  const char* sql;
  int since_version;  ///< the schema version that created it
};
constexpr std::array<SchemaObject, 4> kSchema = {{
    {"table", "contexts",
     "CREATE TABLE contexts (id INTEGER PRIMARY KEY, digest TEXT NOT NULL UNIQUE)", 1},
    {"table", "grasp_evaluations",
     "CREATE TABLE grasp_evaluations (context_id INTEGER NOT NULL, grasp_index INTEGER NOT "
     "NULL, value BLOB NOT NULL, PRIMARY KEY (context_id, grasp_index))",
     1},
    {"table", "deformations",
     "CREATE TABLE deformations (context_id INTEGER NOT NULL, position_index INTEGER NOT NULL, "
     "value BLOB NOT NULL, PRIMARY KEY (context_id, position_index))",
     1},
    {"table", "certified_results",
     "CREATE TABLE certified_results (context_id INTEGER NOT NULL, search_index INTEGER NOT NULL, "
     "value BLOB NOT NULL, PRIMARY KEY (context_id, search_index))",
     2},
}};

// Migrations: migrations()[v] takes a file from user_version v to v + 1: step 0 creates the
// version-1 schema in an empty file, step 1 adds version 2's table of certified results (a
// version-1 cache keeps every record). Every step runs in the same transaction as the
// user_version update, so a killed migration leaves the old version intact.
const std::vector<std::vector<const char*>>& migrations() {
  static const std::vector<std::vector<const char*>> steps = {
      {kSchema[0].sql, kSchema[1].sql, kSchema[2].sql},
      {kSchema[3].sql},
  };
  return steps;
}
static_assert(kSchemaVersion == 2, "add a migration step for the new schema version");

// SQLite said the file is not a database or is corrupt. open() turns it into recovery or
// CacheFileError; met later, while using a store, it is just a CacheError to the caller.
struct BadFile : CacheError {
  explicit BadFile(const std::string& why) : CacheError(why), reason(why) {}
  std::string reason;
};

bool is_busy(int rc) {
  const int primary = rc & 0xFF;
  return primary == SQLITE_BUSY || primary == SQLITE_LOCKED;
}

bool is_bad_file_code(int rc) {
  const int primary = rc & 0xFF;
  return primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT;
}

// SQLITE_BUSY that survived the busy timeout; retried by the transaction loops.
struct Busy : CacheError {
  using CacheError::CacheError;
};

// SQLite reports a full disk as SQLITE_FULL, or, where the write failed outright, as an I/O
// error whose system errno is ENOSPC (or EDQUOT, a quota).
bool is_full(sqlite3* db, int rc) {
  if ((rc & 0xFF) == SQLITE_FULL) return true;
  const int system_error = db ? sqlite3_system_errno(db) : 0;
  return (rc & 0xFF) == SQLITE_IOERR && (system_error == ENOSPC || system_error == EDQUOT);
}

[[noreturn]] void fail(sqlite3* db, int rc, std::string_view what) {
  std::string message = std::string(what) + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
  if (is_busy(rc)) throw Busy(message);
  if (is_bad_file_code(rc)) throw BadFile(db ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
  if (is_full(db, rc)) throw CacheDiskFullError(message);
  throw CacheError(message);
}

struct DbCloser {
  void operator()(sqlite3* db) const noexcept { sqlite3_close_v2(db); }
};
using DbHandle = std::unique_ptr<sqlite3, DbCloser>;

struct StmtFinalizer {
  void operator()(sqlite3_stmt* s) const noexcept { sqlite3_finalize(s); }
};

// A prepared statement, reset on every use so its locks are never held between calls.
class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    sqlite3_stmt* raw = nullptr;
    const int rc = sqlite3_prepare_v3(db, sql.c_str(), static_cast<int>(sql.size()),
                                      SQLITE_PREPARE_PERSISTENT, &raw, nullptr);
    if (rc != SQLITE_OK) fail(db, rc, "preparing `" + sql + "`");
    stmt_.reset(raw);
  }
  sqlite3_stmt* get() const { return stmt_.get(); }
  explicit operator bool() const { return stmt_ != nullptr; }

  Statement& bind(int i, std::int64_t v) {
    check(sqlite3_bind_int64(stmt_.get(), i, v));
    return *this;
  }
  Statement& bind(int i, std::string_view text) {
    check(sqlite3_bind_text(stmt_.get(), i, text.data(), static_cast<int>(text.size()), nullptr));
    return *this;
  }
  Statement& bind_blob(int i, std::string_view bytes) {
    // An empty value must still be a non-NULL blob (the column is NOT NULL).
    check(bytes.empty() ? sqlite3_bind_zeroblob(stmt_.get(), i, 0)
                        : sqlite3_bind_blob(stmt_.get(), i, bytes.data(),
                                            static_cast<int>(bytes.size()), nullptr));
    return *this;
  }
  /// Steps once: true for a row, false when done. Throws Busy or CacheError.
  bool step() {
    const int rc = sqlite3_step(stmt_.get());
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    const int code = sqlite3_extended_errcode(db_);
    sqlite3_reset(stmt_.get());
    if (is_bad_file_code(code)) throw BadFile(sqlite3_errmsg(db_));
    fail(db_, code, std::string("running `") + sqlite3_sql(stmt_.get()) + "`");
  }
  void reset() {
    sqlite3_reset(stmt_.get());
    sqlite3_clear_bindings(stmt_.get());
  }
  std::int64_t column_int(int i) const { return sqlite3_column_int64(stmt_.get(), i); }
  std::string column_text(int i) const {
    const auto* p = sqlite3_column_text(stmt_.get(), i);
    return p ? std::string(reinterpret_cast<const char*>(p),
                           static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), i)))
             : std::string();
  }
  std::string column_blob(int i) const {
    const void* p = sqlite3_column_blob(stmt_.get(), i);
    const int n = sqlite3_column_bytes(stmt_.get(), i);
    return p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(n))
             : std::string();
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail(db_, rc, "binding a parameter");
  }
  sqlite3* db_ = nullptr;
  std::unique_ptr<sqlite3_stmt, StmtFinalizer> stmt_;
};

// Resets a statement when a scope ends, whatever way it ends.
class Use {
 public:
  explicit Use(Statement& s) : s_(s) {}
  ~Use() { s_.reset(); }
  Use(const Use&) = delete;
  Use& operator=(const Use&) = delete;
  Statement* operator->() { return &s_; }

 private:
  Statement& s_;
};

void exec(sqlite3* db, const std::string& sql) {
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  if (rc == SQLITE_OK) return;
  std::string message = error ? error : sqlite3_errstr(rc);
  sqlite3_free(error);
  const int code = sqlite3_extended_errcode(db);
  if (is_bad_file_code(code)) throw BadFile(message);
  if (is_busy(code)) throw Busy("running `" + sql + "`: " + message);
  if (is_full(db, code)) throw CacheDiskFullError("running `" + sql + "`: " + message);
  throw CacheError("running `" + sql + "`: " + message);
}

std::int64_t query_int(sqlite3* db, const std::string& sql) {
  Statement s(db, sql);
  Use use(s);
  return use->step() ? use->column_int(0) : 0;
}

std::string query_text(sqlite3* db, const std::string& sql) {
  Statement s(db, sql);
  Use use(s);
  return use->step() ? use->column_text(0) : std::string();
}

std::vector<std::string> query_column(sqlite3* db, const std::string& sql) {
  Statement s(db, sql);
  Use use(s);
  std::vector<std::string> rows;
  while (use->step()) rows.push_back(use->column_text(0));
  return rows;
}

// Differences between the objects in `schema` (of database `db_name`) and kSchema as of schema
// version `version`; empty when they agree. Objects SQLite makes itself (sqlite_autoindex_*,
// sqlite_stat*) are not compared.
std::vector<std::string> schema_differences(sqlite3* db, const std::string& db_name, int version = kSchemaVersion) {
  Statement s(db, "SELECT type, name, sql FROM \"" + db_name +
                      "\".sqlite_schema WHERE name NOT LIKE 'sqlite\\_%' ESCAPE '\\' "
                      "ORDER BY name");
  Use use(s);
  std::map<std::string, std::pair<std::string, std::string>> found;
  while (use->step()) found[use->column_text(1)] = {use->column_text(0), use->column_text(2)};
  std::vector<std::string> problems;
  for (const auto& object : kSchema) {
    if (object.since_version > version) continue;
    const auto it = found.find(object.name);
    if (it == found.end()) {
      problems.push_back(std::string("missing ") + object.type + " " + object.name);
    } else {
      if (it->second != std::make_pair(std::string(object.type), std::string(object.sql))) {
        problems.push_back(std::string(object.type) + " " + object.name +
                           " differs from this version's: " + it->second.second);
      }
      found.erase(it);
    }
  }
  for (const auto& [name, object] : found) {
    problems.push_back("unexpected " + object.first + " " + name);
  }
  return problems;
}

std::string join(const std::vector<std::string>& parts, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) out += separator;
    out += parts[i];
  }
  return out;
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y%m%dT%H%M%SZ", &tm);
  return buffer;
}

// Moves `file` and its -wal/-shm aside to `<file>.corrupt-<timestamp>[-N]` and returns the new
// name of `file`. The journal files go first: a -wal left beside a fresh database would be
// replayed into it.
fs::path move_aside(const fs::path& file) {
  const std::string base = file.string() + ".corrupt-" + utc_timestamp();
  std::string target = base;
  for (int n = 1; fs::exists(target) || fs::exists(target + "-wal"); ++n) {
    target = base + "-" + std::to_string(n);
  }
  for (const char* suffix : {"-wal", "-shm"}) {
    const fs::path journal = file.string() + suffix;
    std::error_code ec;
    if (fs::exists(journal, ec)) fs::rename(journal, target + suffix);
  }
  fs::rename(file, target);
  return target;
}

// An advisory lock on `<file>.lock` held while a file is checked, repaired or migrated, so that
// processes opening one file at once take turns. Without a writable directory there is no lock
// (and nothing could be repaired there anyway). The holder removes the lock file before it lets
// go, so that no lock file stays beside the cache; a process that was waiting on the removed
// file finds, once it holds that lock, that the name no longer leads to it, and starts over
// with the name's current file, so two processes never both believe they hold the lock.
class OpenLock {
 public:
  explicit OpenLock(const fs::path& file) : name_(file.string() + ".lock") {
    for (;;) {
      fd_ = ::open(name_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (fd_ < 0) return;
      while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
      }
      struct stat held {}, named {};
      if (::fstat(fd_, &held) == 0 && ::stat(name_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
          held.st_ino == named.st_ino) {
        return;
      }
      ::close(fd_);
    }
  }
  ~OpenLock() {
    if (fd_ < 0) return;
    ::unlink(name_.c_str());
    ::close(fd_);  // closing releases the lock
  }
  OpenLock(const OpenLock&) = delete;
  OpenLock& operator=(const OpenLock&) = delete;

 private:
  std::string name_;
  int fd_ = -1;
};

DbHandle open_connection(const std::string& name, bool read_only, const MemoStoreOptions& options) {
  sqlite3* raw = nullptr;
  const int flags =
      (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) |
      SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(name.c_str(), &raw, flags, nullptr);
  DbHandle db(raw);
  if (rc != SQLITE_OK) {
    if (is_bad_file_code(rc)) throw BadFile(sqlite3_errstr(rc));
    fail(db.get(), rc, "opening " + name);
  }
  sqlite3_extended_result_codes(db.get(), 1);
  sqlite3_busy_timeout(db.get(), static_cast<int>(options.busy_timeout.count()));
  return db;
}

// Checks that `db` (database `db_name` of the connection) is a usable cache of a version this
// code knows, without changing it. Returns its user_version; 0 means an empty file. Throws
// BadFile or CacheVersionError.
int inspect(sqlite3* db, const std::string& db_name, bool integrity_check) {
  const int version = static_cast<int>(query_int(db, "PRAGMA \"" + db_name + "\".user_version"));
  if (version > kSchemaVersion) {
    throw CacheVersionError("schema version " + std::to_string(version) +
                            " is newer than this pipegrasp's (" + std::to_string(kSchemaVersion) +
                            "); use a newer pipegrasp or another cache file");
  }
  if (version < 0) throw BadFile("negative schema version " + std::to_string(version));
  const std::int64_t objects =
      query_int(db, "SELECT count(*) FROM \"" + db_name +
                        "\".sqlite_schema WHERE name NOT LIKE 'sqlite\\_%' ESCAPE '\\'");
  if (version == 0 && objects > 0) {
    const auto names =
        query_column(db, "SELECT name FROM \"" + db_name + "\".sqlite_schema ORDER BY name");
    throw BadFile("an SQLite database that is not a pipegrasp cache (it has " + join(names, ", ") +
                  " and no schema version)");
  }
  if (version > 0) {
    const auto problems = schema_differences(db, db_name, version);
    if (!problems.empty()) throw BadFile("wrong schema: " + join(problems, "; "));
  }
  // integrity_check, not quick_check: quick_check does not compare an index with its table, and
  // a corrupt index gives wrong lookups silently. This is the check verify() makes, so a file
  // this function accepts is one `pipegrasp cache verify` accepts too.
  if (integrity_check && version > 0) {
    const auto result = query_column(db, "PRAGMA \"" + db_name + "\".integrity_check(10)");
    if (result != std::vector<std::string>{"ok"}) {
      throw BadFile("failed integrity_check: " + join(result, "; "));
    }
  }
  return version;
}

}  // namespace

std::string_view to_string(RecordKind kind) noexcept {
  switch (kind) {
    case RecordKind::grasp_evaluation: return "grasp_evaluation";
    case RecordKind::deformation: return "deformation";
    case RecordKind::certified_result: return "certified_result";
  }
  return "unknown";
}

struct MemoStore::Impl {
  using Key = std::tuple<std::size_t, std::string, std::int64_t>;

  fs::path path;
  MemoStoreOptions options;
  std::vector<std::string> warnings;
  DbHandle db;  // null when disabled
  bool in_memory = false;

  mutable std::mutex mutex;
  Counters counters;
  std::uint64_t commits = 0;  // from the commit hook
  std::map<Key, std::string> pending;
  std::minstd_rand backoff_rng{static_cast<unsigned>(::getpid())};

  Statement begin_immediate, commit, rollback, begin_read;
  Statement context_insert, context_select;
  std::array<Statement, kKinds> get_by_digest, get_by_id, insert;

  void prepare() {
    sqlite3* d = db.get();
    sqlite3_commit_hook(
        d,
        [](void* self) {
          ++static_cast<Impl*>(self)->commits;
          return 0;
        },
        this);
    begin_immediate = Statement(d, "BEGIN IMMEDIATE");
    begin_read = Statement(d, "BEGIN DEFERRED");
    commit = Statement(d, "COMMIT");
    rollback = Statement(d, "ROLLBACK");
    context_insert =
        Statement(d, "INSERT INTO contexts (digest) VALUES (?1) ON CONFLICT DO NOTHING");
    context_select = Statement(d, "SELECT id FROM contexts WHERE digest = ?1");
    for (std::size_t k = 0; k < kKinds; ++k) {
      const std::string table = kNames[k].table;
      const std::string column = kNames[k].index_column;
      get_by_digest[k] = Statement(d, "SELECT r.value FROM " + table +
                                          " r JOIN contexts c ON c.id = r.context_id "
                                          "WHERE c.digest = ?1 AND r." +
                                          column + " = ?2");
      get_by_id[k] = Statement(
          d, "SELECT value FROM " + table + " WHERE context_id = ?1 AND " + column + " = ?2");
      insert[k] = Statement(d, "INSERT INTO " + table + " (context_id, " + column +
                                   ", value) VALUES (?1, ?2, ?3) ON CONFLICT DO NOTHING");
    }
  }

  void pause_before_retry(int attempt) {
    std::uniform_int_distribution<int> jitter(0, 50);
    std::this_thread::sleep_for(
        std::chrono::milliseconds(20 * (attempt + 1) + jitter(backoff_rng)));
  }

  // Runs `body` inside BEGIN IMMEDIATE ... COMMIT, rolling back on any failure and retrying the
  // whole transaction when a lock could not be had within the busy timeout.
  template <class Body>
  void write_transaction(Body&& body) {
    for (int attempt = 0;; ++attempt) {
      try {
        {
          Use use(begin_immediate);
          use->step();
        }
        try {
          body();
          Use use(commit);
          use->step();
        } catch (...) {
          if (!sqlite3_get_autocommit(db.get())) {
            Use use(rollback);
            try {
              use->step();
            } catch (...) {
            }
          }
          throw;
        }
        return;
      } catch (const Busy& busy) {
        if (attempt >= options.busy_retries) {
          throw CacheError(std::string("cache file stayed locked by other processes: ") +
                           busy.what());
        }
        pause_before_retry(attempt);
      }
    }
  }

  // Read statements: a lock is needed only in rare WAL cases (recovery after a crash), and the
  // busy timeout normally covers them; retry a few times more before giving up.
  template <class Body>
  auto read_retry(Body&& body) {
    for (int attempt = 0;; ++attempt) {
      try {
        return body();
      } catch (const Busy& busy) {
        if (attempt >= options.busy_retries) throw CacheError(busy.what());
        pause_before_retry(attempt);
      }
    }
  }

  std::int64_t context_id(const std::string& digest) {
    {
      Use use(context_insert);
      use->bind(1, digest);
      use->step();
    }
    Use use(context_select);
    use->bind(1, digest);
    if (!use->step()) throw CacheError("context row vanished inside a transaction");
    return use->column_int(0);
  }

  void flush_locked() {
    if (!db || pending.empty()) return;
    std::uint64_t written = 0, duplicates = 0, conflicts = 0;
    // A failed flush drops its records: they are results that can be computed again, and kept
    // they would fail every later flush the same way (a full disk stays full).
    struct DropOnFailure {
      Impl& impl;
      bool done = false;
      ~DropOnFailure() {
        if (done) return;
        impl.counters.records_dropped += impl.pending.size();
        impl.pending.clear();
      }
    } drop_on_failure{*this};
    write_transaction([&] {
      written = duplicates = conflicts = 0;
      std::string current_context;
      std::int64_t id = 0;
      for (const auto& [key, value] : pending) {
        const auto& [k, context, index] = key;
        if (context != current_context || id == 0) {
          id = context_id(context);
          current_context = context;
        }
        Use use(insert[k]);
        use->bind(1, id).bind(2, index).bind_blob(3, value);
        use->step();
        if (sqlite3_changes(db.get()) > 0) {
          ++written;
          continue;
        }
        Use existing(get_by_id[k]);
        existing->bind(1, id).bind(2, index);
        if (existing->step() && existing->column_blob(0) == value) {
          ++duplicates;
        } else {
          ++conflicts;
        }
      }
    });
    drop_on_failure.done = true;
    pending.clear();
    counters.records_written += written;
    counters.put_duplicates += duplicates;
    counters.put_conflicts += conflicts;
  }

  std::optional<std::string> get_locked(std::size_t k, std::string_view context,
                                        std::int64_t index) {
    if (const auto it = pending.find(Key{k, std::string(context), index}); it != pending.end()) {
      return it->second;
    }
    if (!db) return std::nullopt;
    return read_retry([&]() -> std::optional<std::string> {
      Use use(get_by_digest[k]);
      use->bind(1, context).bind(2, index);
      if (use->step()) return use->column_blob(0);
      return std::nullopt;
    });
  }
};

namespace {

void require_digest(std::string_view context) {
  if (!is_digest(context)) {
    throw std::invalid_argument("cache context key must be 32 lowercase hex digits, got \"" +
                                std::string(context) + "\"");
  }
}

// Brings an inspected file to kSchemaVersion (creating the schema in an empty file) and puts
// it in WAL mode. Runs under the open lock; re-reads the version inside the transaction anyway.
void migrate(sqlite3* db, int version, bool in_memory) {
  if (!in_memory && version < kSchemaVersion) {
    // WAL is a property of the file, set once; it needs no transaction open.
    const std::string mode = query_text(db, "PRAGMA journal_mode=WAL");
    if (mode != "wal") throw CacheError("cannot put the cache file in WAL mode (got " + mode + ")");
  }
  while (version < kSchemaVersion) {
    exec(db, "BEGIN IMMEDIATE");
    try {
      const int current = static_cast<int>(query_int(db, "PRAGMA user_version"));
      if (current == version) {
        for (const char* sql : migrations().at(static_cast<std::size_t>(version))) exec(db, sql);
        exec(db, "PRAGMA user_version = " + std::to_string(version + 1));
      }
      exec(db, "COMMIT");
      version = current == version ? version + 1 : current;
    } catch (...) {
      if (!sqlite3_get_autocommit(db)) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
}

}  // namespace

MemoStore::MemoStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MemoStore::MemoStore(MemoStore&&) noexcept = default;
MemoStore& MemoStore::operator=(MemoStore&& other) noexcept {
  if (this != &other) {
    if (impl_) {
      try {
        flush();
      } catch (const std::exception& e) {
        std::cerr << "pipegrasp: cache: " << e.what() << '\n';
      }
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

MemoStore::~MemoStore() {
  if (!impl_) return;
  try {
    flush();
  } catch (const std::exception& e) {
    std::cerr << "pipegrasp: cache: records lost when closing " << impl_->path << ": " << e.what()
              << '\n';
  }
}

MemoStore MemoStore::disabled() { return MemoStore(std::make_unique<Impl>()); }

MemoStore MemoStore::open(const fs::path& path, const MemoStoreOptions& options) {
  if (options.flush_every == 0) throw std::invalid_argument("flush_every must be at least 1");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->options = options;
  impl->in_memory = path == ":memory:";

  if (impl->in_memory) {
    impl->db = open_connection(":memory:", false, options);
    migrate(impl->db.get(), 0, true);
  } else {
    std::error_code ec;
    const bool exists = fs::exists(path, ec);
    if (!exists && !options.create_if_missing) {
      throw CacheFileError("no cache file at " + path.string());
    }
    if (!exists && path.has_parent_path()) {
      fs::create_directories(path.parent_path(), ec);
      if (ec == std::errc::no_space_on_device) {
        throw CacheDiskFullError("cannot create the cache's directory " + path.parent_path().string() + ": " +
                                 ec.message());
      }
      if (ec) {
        throw CacheError("cannot create the cache's directory " + path.parent_path().string() + ": " + ec.message());
      }
    }
    OpenLock lock(path);
    for (int attempt = 0;; ++attempt) {
      try {
        impl->db = open_connection(path.string(), false, options);
        const int version = impl->read_retry(
            [&] { return inspect(impl->db.get(), "main", options.check_on_open); });
        migrate(impl->db.get(), version, false);
        if (version == kSchemaVersion) {
          // A file another process created is already WAL; a file left in rollback mode by
          // some other tool is switched now.
          if (query_text(impl->db.get(), "PRAGMA journal_mode") != "wal") {
            query_text(impl->db.get(), "PRAGMA journal_mode=WAL");
          }
        }
        break;
      } catch (const BadFile& bad) {
        impl->db.reset();
        const std::string problem = path.string() + " is not a usable cache: " + bad.reason;
        if (!options.recover) throw CacheFileError(problem);
        if (attempt > 0) throw CacheError(problem + " (even after starting a fresh file)");
        const fs::path aside = move_aside(path);
        impl->warnings.push_back(problem + "; moved it aside to " + aside.string() +
                                 " and started an empty cache.");
      }
    }
  }
  // NORMAL is safe in WAL mode (a crash loses at most the last commits, never consistency).
  // A 64 MB page cache (SQLite's default is 2 MB) keeps get() from paying a pread per b-tree
  // level on a large file. Memory-mapped I/O would be faster still but turns another process
  // shrinking the file (`pipegrasp cache vacuum` during a batch) into SIGBUS here.
  exec(impl->db.get(), "PRAGMA synchronous=NORMAL");
  exec(impl->db.get(), "PRAGMA cache_size=-65536");
  impl->prepare();
  return MemoStore(std::move(impl));
}

bool MemoStore::enabled() const noexcept { return impl_ && impl_->db != nullptr; }
const fs::path& MemoStore::path() const noexcept { return impl_->path; }
const std::vector<std::string>& MemoStore::warnings() const noexcept { return impl_->warnings; }

void MemoStore::put(RecordKind kind, std::string_view context, std::int64_t index,
                    std::string_view value) {
  require_digest(context);
  std::lock_guard lock(impl_->mutex);
  ++impl_->counters.puts;
  if (!impl_->db) return;
  auto [it, inserted] =
      impl_->pending.try_emplace(Impl::Key{slot(kind), std::string(context), index}, value);
  if (!inserted && it->second != value) ++impl_->counters.put_conflicts;
  if (impl_->pending.size() >= impl_->options.flush_every) impl_->flush_locked();
}

void MemoStore::put(RecordKind kind, std::string_view context, std::int64_t index,
                    std::span<const std::uint8_t> value) {
  put(kind, context, index,
      std::string_view(reinterpret_cast<const char*>(value.data()), value.size()));
}

std::optional<std::string> MemoStore::get(RecordKind kind, std::string_view context,
                                          std::int64_t index) {
  require_digest(context);
  std::lock_guard lock(impl_->mutex);
  auto value = impl_->get_locked(slot(kind), context, index);
  ++(value ? impl_->counters.hits : impl_->counters.misses);
  return value;
}

std::vector<std::optional<std::string>> MemoStore::get_many(RecordKind kind,
                                                            std::string_view context,
                                                            std::span<const std::int64_t> indices) {
  require_digest(context);
  std::lock_guard lock(impl_->mutex);
  const std::size_t k = slot(kind);
  std::vector<std::optional<std::string>> values(indices.size());
  if (impl_->db && !indices.empty()) {
    // One read transaction: one snapshot, one lock acquisition, and the context resolved once.
    impl_->read_retry([&] {
      Use begin(impl_->begin_read);
      begin->step();
      try {
        std::optional<std::int64_t> id;
        {
          Use use(impl_->context_select);
          use->bind(1, context);
          if (use->step()) id = use->column_int(0);
        }
        for (std::size_t i = 0; i < indices.size() && id; ++i) {
          Use use(impl_->get_by_id[k]);
          use->bind(1, *id).bind(2, indices[i]);
          if (use->step()) values[i] = use->column_blob(0);
        }
      } catch (...) {
        Use end(impl_->rollback);
        end->step();
        throw;
      }
      Use end(impl_->commit);
      end->step();
      return 0;
    });
  }
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (!values[i]) {
      const auto it = impl_->pending.find(Impl::Key{k, std::string(context), indices[i]});
      if (it != impl_->pending.end()) values[i] = it->second;
    }
    ++(values[i] ? impl_->counters.hits : impl_->counters.misses);
  }
  return values;
}

void MemoStore::flush() {
  std::lock_guard lock(impl_->mutex);
  impl_->flush_locked();
}

std::size_t MemoStore::pending() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->pending.size();
}

Counters MemoStore::counters() const {
  std::lock_guard lock(impl_->mutex);
  Counters c = impl_->counters;
  c.transactions = impl_->commits;
  return c;
}

Stats MemoStore::stats() {
  std::lock_guard lock(impl_->mutex);
  Stats s;
  s.path = impl_->path.string();
  if (!impl_->db) return s;
  impl_->flush_locked();
  sqlite3* db = impl_->db.get();
  impl_->read_retry([&] {
    s.schema_version = static_cast<int>(query_int(db, "PRAGMA user_version"));
    s.grasp_evaluations =
        static_cast<std::uint64_t>(query_int(db, "SELECT count(*) FROM grasp_evaluations"));
    s.deformations = static_cast<std::uint64_t>(query_int(db, "SELECT count(*) FROM deformations"));
    s.certified_results = static_cast<std::uint64_t>(query_int(db, "SELECT count(*) FROM certified_results"));
    s.contexts = static_cast<std::uint64_t>(query_int(
        db,
        "SELECT count(*) FROM contexts c WHERE EXISTS (SELECT 1 FROM grasp_evaluations "
        "WHERE context_id = c.id) OR EXISTS (SELECT 1 FROM deformations WHERE context_id = c.id) "
        "OR EXISTS (SELECT 1 FROM certified_results WHERE context_id = c.id)"));
    s.page_count = static_cast<std::uint64_t>(query_int(db, "PRAGMA page_count"));
    s.page_size = static_cast<std::uint64_t>(query_int(db, "PRAGMA page_size"));
    s.freelist_pages = static_cast<std::uint64_t>(query_int(db, "PRAGMA freelist_count"));
    s.journal_mode = query_text(db, "PRAGMA journal_mode");
    return 0;
  });
  if (!impl_->in_memory) {
    std::error_code ec;
    const auto size = fs::file_size(impl_->path, ec);
    s.file_bytes = ec ? 0 : size;
    const auto wal = fs::file_size(impl_->path.string() + "-wal", ec);
    s.wal_bytes = ec ? 0 : wal;
  }
  return s;
}

VerifyReport MemoStore::verify() {
  std::lock_guard lock(impl_->mutex);
  VerifyReport report;
  if (!impl_->db) {
    report.ok = true;
    report.messages = {"ok"};
    return report;
  }
  impl_->flush_locked();
  sqlite3* db = impl_->db.get();
  try {
    impl_->read_retry([&] {
      report.messages = query_column(db, "PRAGMA integrity_check");
      return 0;
    });
  } catch (const BadFile& bad) {
    report.messages = {bad.reason};
  }
  if (report.messages == std::vector<std::string>{"ok"}) report.messages.clear();
  const int version = static_cast<int>(query_int(db, "PRAGMA user_version"));
  if (version != kSchemaVersion) {
    report.messages.push_back("schema version " + std::to_string(version) + ", expected " +
                              std::to_string(kSchemaVersion));
  }
  for (auto& problem : schema_differences(db, "main")) report.messages.push_back(problem);
  report.ok = report.messages.empty();
  if (report.ok) report.messages = {"ok"};
  return report;
}

void MemoStore::vacuum() {
  std::lock_guard lock(impl_->mutex);
  if (!impl_->db) return;
  impl_->flush_locked();
  impl_->read_retry([&] {
    exec(impl_->db.get(), "VACUUM");
    if (!impl_->in_memory) exec(impl_->db.get(), "PRAGMA wal_checkpoint(TRUNCATE)");
    return 0;
  });
}

void MemoStore::clear() {
  std::lock_guard lock(impl_->mutex);
  impl_->pending.clear();
  if (!impl_->db) return;
  sqlite3* db = impl_->db.get();
  impl_->write_transaction([&] {
    exec(db, "DELETE FROM grasp_evaluations");
    exec(db, "DELETE FROM deformations");
    exec(db, "DELETE FROM certified_results");
    exec(db, "DELETE FROM contexts");
  });
}

MergeReport MemoStore::merge(const fs::path& other) {
  std::lock_guard lock(impl_->mutex);
  MergeReport report;
  std::error_code ec;
  if (!fs::is_regular_file(other, ec)) throw CacheFileError("no cache file at " + other.string());
  if (!impl_->db) return report;
  if (!impl_->in_memory && fs::equivalent(other, impl_->path, ec)) {
    throw CacheFileError(other.string() + " is this cache's own file");
  }
  // Check the other file on a read-only connection of its own first: ATTACH would accept any
  // file, and a bad one must be reported, never repaired. An older version lacks the tables
  // its successors added, and has no records of their kinds.
  int other_version = 0;
  try {
    DbHandle probe = open_connection(other.string(), true, impl_->options);
    other_version = impl_->read_retry([&] { return inspect(probe.get(), "main", true); });
    if (other_version == 0) {
      // An empty SQLite file (or an empty cache that was never written) has nothing to give.
      return report;
    }
  } catch (const BadFile& bad) {
    throw CacheFileError(other.string() + " is not a usable cache: " + bad.reason);
  } catch (const CacheVersionError& e) {
    throw CacheVersionError(other.string() + ": " + e.what());
  }

  impl_->flush_locked();
  sqlite3* db = impl_->db.get();
  {
    const std::string other_name = other.string();  // bound without a copy: keep it alive
    Statement attach(db, "ATTACH DATABASE ?1 AS other");
    Use use(attach);
    use->bind(1, other_name);
    use->step();
  }
  try {
    impl_->write_transaction([&] {
      report = MergeReport{};
      for (const RecordKind kind : kAllKinds) {
        if (kNames[slot(kind)].since_version > other_version) continue;
        const std::string table = kNames[slot(kind)].table;
        const std::string column = kNames[slot(kind)].index_column;
        const std::string both = " FROM other." + table +
                                 " o JOIN other.contexts oc ON oc.id = o.context_id "
                                 "JOIN main.contexts mc ON mc.digest = oc.digest JOIN main." +
                                 table + " m ON m.context_id = mc.id AND m." + column + " = o." +
                                 column;
        report.already_present += static_cast<std::uint64_t>(
            query_int(db, "SELECT count(*)" + both + " WHERE m.value = o.value"));
        Statement conflicts(db, "SELECT oc.digest, o." + column + both +
                                    " WHERE m.value IS NOT o.value ORDER BY oc.digest, o." +
                                    column);
        Use use(conflicts);
        while (use->step()) {
          ++report.conflict_count;
          if (report.conflicts.size() < kMaxReportedConflicts) {
            report.conflicts.push_back({kind, use->column_text(0), use->column_int(1)});
          }
        }
      }
      // Only contexts that have records: an empty context would only bloat this store.
      std::string with_records;
      for (const RecordKind kind : kAllKinds) {
        if (kNames[slot(kind)].since_version > other_version) continue;
        with_records += std::string(with_records.empty() ? "" : " OR ") + "EXISTS (SELECT 1 FROM other." +
                        kNames[slot(kind)].table + " WHERE context_id = oc.id)";
      }
      exec(db, "INSERT INTO main.contexts (digest) SELECT digest FROM other.contexts oc WHERE " + with_records +
                   " ON CONFLICT DO NOTHING");
      for (const RecordKind kind : kAllKinds) {
        if (kNames[slot(kind)].since_version > other_version) continue;
        const std::string table = kNames[slot(kind)].table;
        const std::string column = kNames[slot(kind)].index_column;
        exec(db, "INSERT INTO main." + table + " (context_id, " + column +
                     ", value) SELECT mc.id, o." + column + ", o.value FROM other." + table +
                     " o JOIN other.contexts oc ON oc.id = o.context_id JOIN main.contexts mc ON "
                     "mc.digest = oc.digest WHERE true ON CONFLICT DO NOTHING");
        const auto added = static_cast<std::uint64_t>(sqlite3_changes64(db));
        (kind == RecordKind::grasp_evaluation ? report.added_grasp_evaluations
         : kind == RecordKind::deformation    ? report.added_deformations
                                              : report.added_certified_results) = added;
      }
    });
  } catch (...) {
    sqlite3_exec(db, "DETACH DATABASE other", nullptr, nullptr, nullptr);
    throw;
  }
  exec(db, "DETACH DATABASE other");
  return report;
}

std::vector<Record> MemoStore::dump() {
  std::lock_guard lock(impl_->mutex);
  std::vector<Record> records;
  if (!impl_->db) return records;
  impl_->flush_locked();
  for (const RecordKind kind : kAllKinds) {
    const std::string table = kNames[slot(kind)].table;
    const std::string column = kNames[slot(kind)].index_column;
    Statement s(impl_->db.get(),
                "SELECT c.digest, r." + column + ", r.value FROM " + table +
                    " r JOIN contexts c ON c.id = r.context_id ORDER BY c.digest, r." + column);
    Use use(s);
    while (use->step()) {
      records.push_back({kind, use->column_text(0), use->column_int(1), use->column_blob(2)});
    }
  }
  return records;
}

}  // namespace pipegrasp::cache

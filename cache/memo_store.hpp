#pragma once
// The memo store: every grasp evaluation and every deformation (O2) result, kept in one SQLite
// file and reused by later orders and reruns.
//
// Records. A record is a key (kind, context, index) and a value. The context is the 32-hex
// digest of everything the result depends on (see content_hash.hpp); the index is the grasp's
// grid index (RecordKind::grasp_evaluation), the grasp position's index
// (RecordKind::deformation) or which exhaustive search it was (RecordKind::certified_result).
// The value is an opaque byte string that the evaluator serialises;
// the store never looks inside it. Because keys are content hashes, a key's value never
// changes: writing a key that is already stored keeps the stored value, and a different value
// for a stored key is counted as a conflict (Counters::put_conflicts, MergeReport::conflicts),
// which means a bug (a result that is not a pure function of its key).
//
// Writes are batched. put() buffers the record in memory; flush() writes every buffered record
// in one `BEGIN IMMEDIATE` transaction; put() flushes by itself once
// MemoStoreOptions::flush_every records are buffered; the destructor flushes what is left.
// get() sees buffered records too, so a caller reads its own writes before they are flushed.
// Records are durable once flush() returns. A process killed at any moment loses at most its
// unflushed records and leaves a file that opens and passes `PRAGMA integrity_check`
// (SQLite's WAL journal guarantees this; nothing here is written outside a transaction).
//
// Sharing. Several processes may use one file at once: the file is in WAL mode (readers never
// wait for writers), every connection waits up to MemoStoreOptions::busy_timeout for a lock and
// then retries the transaction up to busy_retries times before failing. Opening is serialised
// between processes by an advisory lock on `<file>.lock` (removed again once the file is open), so
// that two processes that meet a corrupt file do not both move files aside.
//
// Thread-safety. One MemoStore may be shared by any number of threads: every member function
// takes one internal mutex, so calls are serialised on the store's single connection. get()
// costs microseconds and evaluations cost milliseconds, so this does not limit the evaluator's
// parallelism; a thread that wants no contention at all may open its own MemoStore on the same
// file instead (each is a separate connection, coordinated by SQLite's file locks).
//
// Faults on open. When MemoStoreOptions::recover is true (the default), a file that is not a
// usable cache — truncated, not an SQLite database, an SQLite database with other tables, or
// failing `PRAGMA integrity_check` — is moved aside to `<file>.corrupt-<YYYYMMDDTHHMMSSZ>` (UTC;
// its -wal and -shm likewise, unless SQLite already discarded an invalid -wal) and replaced
// by a fresh, empty cache; open() then succeeds and warnings() describes what happened. The
// run goes on with an empty cache, so its results equal a run without a cache. A file written
// by a newer pipegrasp (user_version greater than kSchemaVersion) is different: it is refused
// with CacheVersionError and left untouched, since that pipegrasp may be using it right now
// and its contents are probably good. Callers that want the run to go on anyway may catch it
// and use MemoStore::disabled().
//
// Errors. Problems with a file the user named (missing with create_if_missing off, not a
// cache, newer version) are CacheFileError. Failures while using a good store (disk full, I/O
// error, lock timeout after all retries) are CacheError; a full disk, on open or later, is its
// subclass CacheDiskFullError. All carry SQLite's message.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pipegrasp::cache {

/// The cache file used when the user names none, relative to the current directory. Its parent
/// directory is created on open.
inline constexpr std::string_view kDefaultCachePath = "cache/pipegrasp.sqlite";

/// The schema this code reads and writes, stored in `PRAGMA user_version`. Bump it, and add a
/// migration step in memo_store.cpp, whenever the tables change.
/// 2: certified results (RecordKind::certified_result).
inline constexpr int kSchemaVersion = 2;

/// A failure while using a store that opened fine.
class CacheError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that cannot be used as a cache as it stands: missing, not a cache, or (subclass)
/// written by a newer version. Raised only when the store is not allowed to repair it.
class CacheFileError : public CacheError {
 public:
  using CacheError::CacheError;
};

/// A write that failed because the file system under the cache is full (SQLITE_FULL, ENOSPC,
/// EDQUOT). Callers go on without the cache: the results do not depend on it.
class CacheDiskFullError : public CacheError {
 public:
  using CacheError::CacheError;
};

/// A cache file whose schema version is newer than kSchemaVersion.
class CacheVersionError : public CacheFileError {
 public:
  using CacheFileError::CacheFileError;
};

enum class RecordKind {
  grasp_evaluation,  ///< (context, grasp grid index) → the evaluator's result for that grasp
  deformation,       ///< (context, grasp position index) → the O2 result for that position
  certified_result,  ///< (context, search index) → the outcome of an exhaustive search
};

/// "grasp_evaluation", "deformation" or "certified_result", as in stats() output.
std::string_view to_string(RecordKind kind) noexcept;

struct MemoStoreOptions {
  /// put() writes the buffer in one transaction when it holds this many records (≥ 1).
  std::size_t flush_every = 1000;
  /// How long one statement waits for another connection's lock before SQLITE_BUSY.
  std::chrono::milliseconds busy_timeout{10'000};
  /// How many times a write transaction that still met SQLITE_BUSY is retried (with a short
  /// randomised pause) before CacheError.
  int busy_retries = 5;
  /// Move a bad file aside and start afresh (true), or refuse it with CacheFileError (false).
  bool recover = true;
  /// Create the file (and its directory) when it does not exist. When false a missing file is
  /// a CacheFileError.
  bool create_if_missing = true;
  /// Run `PRAGMA integrity_check` on open, the check verify() makes, so that open() and
  /// `pipegrasp cache verify` agree on what a usable cache is (quick_check, cheaper, misses an
  /// index that disagrees with its table). It finds a truncated file. Turn off only for files
  /// known to be good.
  bool check_on_open = true;
};

/// Monotonic counters of one MemoStore since it was opened.
struct Counters {
  std::uint64_t hits = 0;             ///< get() calls (or get_many() elements) that found a value
  std::uint64_t misses = 0;           ///< ... that found none
  std::uint64_t puts = 0;             ///< put() calls
  std::uint64_t records_written = 0;  ///< records newly stored by flush()
  std::uint64_t put_duplicates = 0;   ///< flushed records whose key was stored with this value
  std::uint64_t put_conflicts = 0;    ///< flushed records whose key was stored with another value
  std::uint64_t transactions = 0;     ///< write transactions committed by this connection
  std::uint64_t records_dropped = 0;  ///< buffered records discarded by flushes that failed
};

struct Stats {
  std::string path;        ///< the file, or ":memory:"
  int schema_version = 0;  ///< PRAGMA user_version
  std::uint64_t grasp_evaluations = 0;
  std::uint64_t deformations = 0;
  std::uint64_t certified_results = 0;
  std::uint64_t contexts = 0;  ///< distinct context keys that have at least one record
  std::uint64_t page_count = 0;
  std::uint64_t page_size = 0;
  std::uint64_t freelist_pages = 0;
  std::uint64_t file_bytes = 0;  ///< size of the database file on disk
  std::uint64_t wal_bytes = 0;   ///< size of its -wal file (not yet checkpointed pages)
  std::string journal_mode;
};

struct VerifyReport {
  bool ok = false;
  /// "ok" when ok, else each problem found (integrity_check lines, schema differences).
  std::vector<std::string> messages;
};

/// A key stored in both stores with different values.
struct MergeConflict {
  RecordKind kind;
  std::string context;
  std::int64_t index = 0;
};

struct MergeReport {
  std::uint64_t added_grasp_evaluations = 0;
  std::uint64_t added_deformations = 0;
  std::uint64_t added_certified_results = 0;
  std::uint64_t already_present = 0;     ///< records of the other store this one had, same value
  std::uint64_t conflict_count = 0;      ///< records of the other store this one had, other value
  std::vector<MergeConflict> conflicts;  ///< the first (at most 100) conflicts, in key order
};

/// One stored record, as dump() returns it.
struct Record {
  RecordKind kind;
  std::string context;
  std::int64_t index = 0;
  std::string value;
  friend bool operator==(const Record&, const Record&) = default;
};

class MemoStore {
 public:
  /// Opens (creating, migrating or recovering as the options allow) the cache file at `path`.
  /// ":memory:" opens a private in-memory store that vanishes with the object.
  static MemoStore open(const std::filesystem::path& path, const MemoStoreOptions& options = {});
  /// A store that keeps nothing: get() always misses (counted as misses), put() and the
  /// maintenance calls do nothing, stats() is all zero. For `--cache off`.
  static MemoStore disabled();

  MemoStore(MemoStore&&) noexcept;
  MemoStore& operator=(MemoStore&&) noexcept;
  MemoStore(const MemoStore&) = delete;
  MemoStore& operator=(const MemoStore&) = delete;
  /// Flushes buffered records. A failure here cannot be reported and is printed on stderr;
  /// call flush() first to handle it.
  ~MemoStore();

  bool enabled() const noexcept;
  /// The file, ":memory:", or "" when disabled.
  const std::filesystem::path& path() const noexcept;
  /// What open() did that the user should hear about (a file moved aside and why), one
  /// complete sentence each. Empty when the file opened as it was.
  const std::vector<std::string>& warnings() const noexcept;

  /// Buffers a record (see the file comment). `context` must satisfy is_digest(), else
  /// std::invalid_argument. May flush, and so throw CacheError.
  void put(RecordKind kind, std::string_view context, std::int64_t index, std::string_view value);
  void put(RecordKind kind, std::string_view context, std::int64_t index,
           std::span<const std::uint8_t> value);

  /// The stored (or buffered) value for the key, or nothing. Counts a hit or a miss. Costs
  /// about 5–10 µs, mostly SQLite taking and dropping its WAL read lock; prefer get_many() for
  /// a batch of grasps.
  std::optional<std::string> get(RecordKind kind, std::string_view context, std::int64_t index);
  /// get() for many indices of one context in one read transaction (one snapshot; about 2 µs
  /// per index); the result is parallel to `indices`. Counts one hit or miss per element.
  std::vector<std::optional<std::string>> get_many(RecordKind kind, std::string_view context,
                                                   std::span<const std::int64_t> indices);

  /// Writes every buffered record in one transaction. No-op when nothing is buffered. When the
  /// transaction fails (CacheError, CacheDiskFullError on a full disk) the buffered records are
  /// discarded (Counters::records_dropped): they can be computed again, and the store stays
  /// usable, so a later flush, or the destructor's, does not fail on them again.
  void flush();
  /// Records buffered and not yet flushed.
  std::size_t pending() const;

  Counters counters() const;
  /// Flushes, then counts. Counts are exact (they read the tables), so this is O(records).
  Stats stats();
  /// Flushes, then runs `PRAGMA integrity_check` and compares the schema with this version's.
  VerifyReport verify();
  /// Flushes, rebuilds the file without free pages and truncates the WAL.
  void vacuum();
  /// Drops every record (buffered ones too) and every context.
  void clear();
  /// Adds every record of the cache at `other` that this one lacks, in one transaction. A key
  /// present in both with different values is left as it is here and reported. `other` is
  /// opened read-only and never repaired: a missing or bad file, or this store's own file, is
  /// a CacheFileError.
  MergeReport merge(const std::filesystem::path& other);
  /// Every record, sorted by (kind, context, index). For tests and diffing two caches.
  std::vector<Record> dump();

 private:
  struct Impl;
  explicit MemoStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipegrasp::cache

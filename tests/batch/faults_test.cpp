// `pipegrasp batch` under hostile input and faults, run as a user would: a one-byte order, a
// bad or full --out, a full disk under the cache, kill -9 at every rename between an order's
// programs and its result, stale temporaries, directory loops, unreadable entries and
// YAML-named directories, SIGINT and SIGTERM. Disks are made full with a small tmpfs mounted in
// a private mount namespace (unshare -m), which vanishes with the command; tests that need a
// mount, a privilege drop or strace skip saying which and why when it cannot be had.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "coarse_jobs.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using pipegrasp::batch_test::read_file;
using pipegrasp::batch_test::replace_once;

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// Every file below `dir` with its contents, by path relative to `dir`.
std::map<std::string, std::string> files_below(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files[fs::relative(entry.path(), dir).generic_string()] = read_file(entry.path());
  }
  return files;
}

std::vector<std::string> temporaries_below(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& [name, contents] : files_below(dir)) {
    if (name.find(".tmp-") != std::string::npos) found.push_back(name);
  }
  return found;
}

using pipegrasp::batch_test::without_volatile;

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::temp_directory_path() / ("pipegrasp-faults-" + std::to_string(::getpid()) + "-" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(work_);
    fs::create_directories(work_ / "jobs");
    base_ = pipegrasp::batch_test::coarse_jobs(work_ / "jobs");
  }
  void TearDown() override {
    std::error_code ec;
    for (const auto& entry : fs::recursive_directory_iterator(work_, fs::directory_options::skip_permission_denied, ec)) {
      if (entry.is_directory(ec)) fs::permissions(entry.path(), fs::perms::owner_all, fs::perm_options::add, ec);
    }
    if (!HasFailure()) fs::remove_all(work_, ec);
  }

  void order(const std::string& dir, const std::string& id, int seed = 1,
             const std::function<void(std::string&)>& edit = {}) {
    std::string text = base_;
    replace_once(text, "id: pipe1-fiab", "id: " + id);
    replace_once(text, "seed: 1,", "seed: " + std::to_string(seed) + ",");
    if (edit) edit(text);
    write(work_ / "jobs" / dir / (id + ".yaml"), text);
  }

  static std::string binary() { return "'" + std::string(PIPEGRASP_BINARY_DIR) + "/pipegrasp'"; }

  // Runs `command` (a shell command line) in the work directory; stdout and stderr to
  // TAG.stdout and TAG.stderr. Returns the exit status, or 128 + the signal that ended it.
  int shell(const std::string& command, const std::string& tag = "cmd") {
    const std::string line = "cd '" + work_.string() + "' && { " + command + " ; } >'" + tag + ".stdout' 2>'" + tag +
                             ".stderr'";
    const int raw = std::system(line.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  }
  int pipegrasp(const std::string& args, const std::string& tag = "cmd") {
    return shell(timeout() + binary() + " " + args, tag);
  }
  static std::string timeout() {
    return "timeout " + std::to_string(pipegrasp::cli_test::scaled_timeout(120)) + " ";
  }
  // strace'd commands: LeakSanitizer cannot run under ptrace, so a sanitizer build's leak check
  // is off for them (harmless elsewhere).
  static std::string strace() {
    return "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" strace -f -o /dev/null ";
  }
  std::string stderr_of(const std::string& tag = "cmd") { return read_file(work_ / (tag + ".stderr")); }
  json load(const fs::path& relative) { return json::parse(read_file(work_ / relative)); }

  // Whether a tmpfs can be mounted in a private mount namespace; `why` says why not.
  bool can_mount(std::string& why) {
    const int status = shell("unshare --mount --propagation private sh -c 'mkdir -p probe-mount && mount -t tmpfs "
                             "-o size=64k tmpfs probe-mount'",
                             "mount-probe");
    why = "cannot mount a small tmpfs in a private mount namespace (needs root or CAP_SYS_ADMIN, "
          "util-linux unshare and mount): " + stderr_of("mount-probe");
    return status == 0;
  }

  // Runs `command` with a tmpfs of `options` mounted at `mount_point` (relative to the work
  // directory), after `setup`, in a private mount namespace that vanishes with it.
  int with_tmpfs(const std::string& mount_point, const std::string& options, const std::string& setup,
                 const std::string& command, const std::string& tag = "cmd") {
    write(work_ / (tag + ".sh"), "set -e\nmkdir -p '" + mount_point + "'\nmount -t tmpfs -o " + options + " tmpfs '" +
                                     mount_point + "'\n" + setup + "\nset +e\n" + command + "\n");
    return shell("unshare --mount --propagation private sh '" + tag + ".sh'", tag);
  }

  fs::path work_;
  std::string base_;
};

#define EXPECT_HAS(haystack, needle) \
  EXPECT_NE((haystack).find(needle), std::string::npos) << "in: " << (haystack)

// --- hostile orders ---------------------------------------------------------------------------

TEST_F(Faults, AOneByteOrderIsARowAndStallsNothing) {
  order("a", "good");
  write(work_ / "jobs/a/comma.yaml", ",");
  write(work_ / "jobs/a/bracket.yaml", "]");
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(pipegrasp("batch jobs/a --out out --cache off"), 2) << stderr_of();
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(60));
  const json summary = load("out/summary.json");
  ASSERT_EQ(summary["rows"].size(), 3u);
  EXPECT_EQ(summary["rows"][0]["file"], "bracket.yaml");
  EXPECT_EQ(summary["rows"][0]["status"], "invalid");
  EXPECT_HAS(summary["rows"][0]["error"].get<std::string>(), "jobs/a/bracket.yaml:1:1: (file): YAML syntax error");
  EXPECT_EQ(summary["rows"][1]["status"], "invalid");
  EXPECT_HAS(summary["rows"][1]["error"].get<std::string>(),
             "jobs/a/comma.yaml:1:1: (file): YAML syntax error: unexpected ','");
  EXPECT_EQ(summary["rows"][2]["status"], "ok");
}

TEST_F(Faults, ADuplicateIdIsReportedAtItsIdField) {
  order("d", "same");
  write(work_ / "jobs/d/x-copy.yaml", read_file(work_ / "jobs/d/same.yaml"));
  ASSERT_EQ(pipegrasp("batch jobs/d --out out --cache off"), 2) << stderr_of();
  const json summary = load("out/summary.json");
  ASSERT_EQ(summary["rows"].size(), 2u);
  EXPECT_EQ(summary["rows"][0]["status"], "ok");
  EXPECT_EQ(summary["rows"][1]["error"], "jobs/d/x-copy.yaml:4:5: id: 'same' is already the id of same.yaml in this batch");
}

// --- the directory walk -----------------------------------------------------------------------

TEST_F(Faults, LoopsBrokenLinksAndYamlNamedDirectoriesAreRows) {
  order("w", "good");
  fs::create_symlink(".", work_ / "jobs/w/loop");  // DIR itself: a loop
  fs::create_symlink("nowhere.yaml", work_ / "jobs/w/gone.yaml");
  fs::create_symlink("self.yaml", work_ / "jobs/w/self.yaml");  // a link to itself
  fs::create_directories(work_ / "jobs/w/folder.yaml");
  ASSERT_EQ(pipegrasp("batch jobs/w --out out --cache off"), 2) << stderr_of();
  const json summary = load("out/summary.json");
  std::map<std::string, json> rows;
  for (const auto& row : summary["rows"]) rows[row["file"]] = row;
  ASSERT_EQ(rows.size(), 5u) << summary.dump(2);
  EXPECT_EQ(rows["good.yaml"]["status"], "ok");
  for (const char* name : {"loop", "gone.yaml", "self.yaml", "folder.yaml"}) {
    EXPECT_EQ(rows[name]["status"], "invalid") << name;
  }
  EXPECT_HAS(rows["loop"]["error"].get<std::string>(), "jobs/w/loop:1:1: (file): directory loop: this is DIR itself");
  EXPECT_HAS(rows["gone.yaml"]["error"].get<std::string>(), "broken symbolic link");
  EXPECT_HAS(rows["self.yaml"]["error"].get<std::string>(), "symbolic link loop");
  EXPECT_HAS(rows["folder.yaml"]["error"].get<std::string>(), "is a directory, not an order file");
}

// As root, read permissions do not apply; the capabilities that override them are dropped.
std::string without_override(bool& possible, std::string& why) {
  if (::geteuid() != 0) {
    possible = true;
    return "";
  }
  possible = std::system("setpriv --bounding-set=-dac_override,-dac_read_search true >/dev/null 2>&1") == 0;
  why = "running as root, needs setpriv (util-linux) to drop CAP_DAC_OVERRIDE for permissions to apply";
  return "setpriv --bounding-set=-dac_override,-dac_read_search ";
}

TEST_F(Faults, AnUnreadableDirectoryIsARow) {
  bool possible = false;
  std::string why;
  const std::string prefix = without_override(possible, why);
  if (!possible) GTEST_SKIP() << why;
  order("u", "good");
  fs::create_directories(work_ / "jobs/u/locked");
  write(work_ / "jobs/u/locked/hidden-order.yaml", base_);
  fs::permissions(work_ / "jobs/u/locked", fs::perms::none);
  ASSERT_EQ(shell(prefix + timeout() + binary() + " batch jobs/u --out out --cache off"), 2) << stderr_of();
  const json summary = load("out/summary.json");
  ASSERT_EQ(summary["rows"].size(), 2u) << summary.dump(2);
  EXPECT_EQ(summary["rows"][0]["status"], "ok");
  EXPECT_EQ(summary["rows"][1]["file"], "locked");
  EXPECT_HAS(summary["rows"][1]["error"].get<std::string>(), "cannot read directory: Permission denied");
}

// --- a bad --out: found before any work, bad input ----------------------------------------------

TEST_F(Faults, AnOutThatIsAFileIsBadInputBeforeAnyWork) {
  order("o", "p");
  write(work_ / "taken", "a file");
  ASSERT_EQ(pipegrasp("batch jobs/o --out taken --cache off"), 2) << stderr_of();
  EXPECT_EQ(stderr_of(), "taken:1:1: --out: is a file, not a directory\n");
  ASSERT_EQ(pipegrasp("run jobs/o/p.yaml --out taken --cache off"), 2) << stderr_of();
  EXPECT_EQ(stderr_of(), "taken:1:1: --out: is a file, not a directory\n");
  ASSERT_EQ(pipegrasp("batch jobs/o --out taken/below --cache off"), 2) << stderr_of();
  EXPECT_HAS(stderr_of(), "taken/below:1:1: --out: cannot create the output directory: Not a directory");
}

TEST_F(Faults, AnOutWithoutPermissionIsBadInputBeforeAnyWork) {
  bool possible = false;
  std::string why;
  const std::string prefix = without_override(possible, why);
  if (!possible) GTEST_SKIP() << why;
  order("o", "p");
  fs::create_directories(work_ / "closed");
  fs::permissions(work_ / "closed", fs::perms::owner_read | fs::perms::owner_exec);
  ASSERT_EQ(shell(prefix + timeout() + binary() + " batch jobs/o --out closed --cache off"), 2) << stderr_of();
  EXPECT_EQ(stderr_of(), "closed:1:1: --out: cannot write in the output directory: Permission denied\n");
  ASSERT_EQ(shell(prefix + timeout() + binary() + " batch jobs/o --out closed/sub --cache off"), 2) << stderr_of();
  EXPECT_EQ(stderr_of(), "closed/sub:1:1: --out: cannot create the output directory: Permission denied\n");
  EXPECT_TRUE(fs::is_empty(work_ / "closed"));
}

TEST_F(Faults, AReadOnlyOrFullOutIsBadInputBeforeAnyWork) {
  std::string why;
  if (!can_mount(why)) GTEST_SKIP() << why;
  order("o", "p");
  const std::string batch = timeout() + binary() + " batch jobs/o --cache off --out ";
  ASSERT_EQ(with_tmpfs("ro", "ro,size=1m", "", batch + "ro/out"), 2) << stderr_of();
  EXPECT_EQ(stderr_of(), "ro/out:1:1: --out: cannot create the output directory: Read-only file system\n");
  ASSERT_EQ(with_tmpfs("ro", "ro,size=1m", "", batch + "ro"), 2) << stderr_of();
  EXPECT_EQ(stderr_of(), "ro:1:1: --out: cannot write in the output directory: Read-only file system\n");
  ASSERT_EQ(with_tmpfs("full", "size=256k", "cat /dev/zero >full/filler 2>/dev/null || true", batch + "full"), 2)
      << stderr_of();
  EXPECT_EQ(stderr_of(), "full:1:1: --out: the output directory's file system is full (No space left on device)\n");
  ASSERT_EQ(with_tmpfs("full", "size=256k", "cat /dev/zero >full/filler 2>/dev/null || true",
                       timeout() + binary() + " run jobs/o/p.yaml --cache off --out full"),
            2)
      << stderr_of();
  EXPECT_HAS(stderr_of(), "--out: the output directory's file system is full");
}

// --- a full disk under the cache: a warning, and the results and summaries all the same --------

TEST_F(Faults, AFullDiskUnderTheCacheIsAWarning) {
  std::string why;
  if (!can_mount(why)) GTEST_SKIP() << why;
  for (const char* id : {"f1", "f2"}) order("f", id, id[1] - '0');
  ASSERT_EQ(pipegrasp("batch jobs/f --out reference --cache off"), 0) << stderr_of();
  const json reference = without_volatile(load("reference/summary.json"));
  // Room for the empty cache and its WAL index, not for the records of one order.
  ASSERT_EQ(with_tmpfs("cachefs", "size=160k", "",
                       timeout() + binary() + " batch jobs/f --out filling --cache cachefs/c.sqlite"),
            0)
      << stderr_of();
  EXPECT_HAS(stderr_of(), "pipegrasp: warning: cache write failed");
  EXPECT_EQ(without_volatile(load("filling/summary.json")), reference);
  for (const char* id : {"f1", "f2"}) {
    EXPECT_EQ(without_volatile(load(std::string("filling/") + id + "/result.json")),
              without_volatile(load(std::string("reference/") + id + "/result.json")));
  }
  // Full before the cache is even created.
  ASSERT_EQ(with_tmpfs("cachefs", "size=64k", "cat /dev/zero >cachefs/filler 2>/dev/null || true",
                       timeout() + binary() + " batch jobs/f --out full --cache cachefs/c.sqlite"),
            0)
      << stderr_of();
  EXPECT_HAS(stderr_of(), "going on without the cache");
  EXPECT_EQ(without_volatile(load("full/summary.json")), reference);
}

// --- kill -9 between an order's programs and its result, at every rename ----------------------

TEST_F(Faults, AKillAtAnyRenameLeavesNoResultBesideOtherPrograms) {
  if (std::system("strace -V >/dev/null 2>&1") != 0) GTEST_SKIP() << "strace is not installed (scripts/setup.sh installs it)";
  order("k", "p");
  ASSERT_EQ(pipegrasp("batch jobs/k --out old --cache c.sqlite"), 0) << stderr_of();
  // Another trajectory: other joints, so other programs, report and result.
  order("k", "p", 1, [](std::string& t) { replace_once(t, "[1200, -650, 746]", "[1200, -640, 746]"); });
  ASSERT_EQ(pipegrasp("batch jobs/k --out new --cache c.sqlite"), 0) << stderr_of();
  const auto old_files = files_below(work_ / "old"), new_files = files_below(work_ / "new");
  ASSERT_NE(old_files.at("p/result.json"), new_files.at("p/result.json"));
  ASSERT_NE(old_files.at("p/report.html"), new_files.at("p/report.html"));
  int kills = 0;
  for (int k = 1; k < 20; ++k) {
    const fs::path out = work_ / ("kill" + std::to_string(k));
    fs::copy(work_ / "old", out, fs::copy_options::recursive);
    const int status = shell(strace() + "-e trace=rename -e inject=rename:signal=KILL:when=" +
                             std::to_string(k) + " " + binary() + " batch jobs/k --cache c.sqlite --out " +
                             out.filename().string());
    if (status == 0) break;  // fewer renames than k: the run completed
    ASSERT_EQ(status, 128 + SIGKILL) << stderr_of();
    ++kills;
    const auto now = files_below(out);
    // A result.json present is the old run's or the new one's, and every file of the order's
    // directory is that run's; a summary present is the new batch's, which ended.
    // Timings differ between runs: JSON is compared without them.
    const auto same = [](const std::string& name, const std::string& a, const std::string& b) {
      return name.ends_with(".json") ? without_volatile(json::parse(a)) == without_volatile(json::parse(b)) : a == b;
    };
    const auto of_run = [&](const std::map<std::string, std::string>& run) {
      for (const auto& [name, contents] : now) {
        if (name.starts_with("p/") && (!run.count(name) || !same(name, run.at(name), contents))) return false;
      }
      return true;
    };
    if (now.count("p/result.json")) {
      const bool old_result = same("p/result.json", now.at("p/result.json"), old_files.at("p/result.json"));
      EXPECT_TRUE(old_result || same("p/result.json", now.at("p/result.json"), new_files.at("p/result.json")))
          << "rename " << k;
      EXPECT_TRUE(of_run(old_result ? old_files : new_files)) << "programs of another run, rename " << k;
    }
    if (now.count("summary.json")) {
      EXPECT_TRUE(same("summary.json", now.at("summary.json"), new_files.at("summary.json"))) << "rename " << k;
      EXPECT_TRUE(of_run(new_files)) << "rename " << k;
    }
    // The rerun completes the batch exactly and leaves no temporary behind.
    ASSERT_EQ(pipegrasp("batch jobs/k --cache c.sqlite --out " + out.filename().string()), 0) << stderr_of();
    auto rerun = files_below(out);
    EXPECT_EQ(without_volatile(json::parse(rerun.at("summary.json"))),
              without_volatile(json::parse(new_files.at("summary.json"))));
    EXPECT_EQ(without_volatile(json::parse(rerun.at("p/result.json"))),
              without_volatile(json::parse(new_files.at("p/result.json"))));
    EXPECT_TRUE(temporaries_below(out).empty());
  }
  EXPECT_GE(kills, 5) << "programs, report, result and three summaries are each one rename";
}

TEST_F(Faults, ARerunRemovesTheTemporariesOfAKilledRun) {
  if (std::system("strace -V >/dev/null 2>&1") != 0) GTEST_SKIP() << "strace is not installed (scripts/setup.sh installs it)";
  order("t", "p");
  int left = 0;
  for (int k = 1; k <= 6; ++k) {
    const std::string out = "out" + std::to_string(k);
    // Killed at the k-th fdatasync: inside write_file_atomically, with its temporary written.
    const int status = shell(strace() + "-e trace=fdatasync -e inject=fdatasync:signal=KILL:when=" +
                             std::to_string(k) + " " + binary() + " batch jobs/t --cache off --out " + out);
    if (status == 0) break;
    left += !temporaries_below(work_ / out).empty();
    ASSERT_EQ(pipegrasp("batch jobs/t --cache off --out " + out), 0) << stderr_of();
    EXPECT_TRUE(temporaries_below(work_ / out).empty()) << out;
  }
  EXPECT_GE(left, 3) << "the kills should have left temporaries";
  // Temporaries of a live process or of another host are not stale.
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  std::string host_name = host;
  for (char& c : host_name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_') c = '_';
  }
  write(work_ / "out1/p/.report.html.tmp-otherhost-1", "x");
  write(work_ / ("out1/p/.report.html.tmp-" + host_name + "-" + std::to_string(::getpid())), "x");
  ASSERT_EQ(pipegrasp("batch jobs/t --cache off --out out1"), 0) << stderr_of();
  EXPECT_EQ(temporaries_below(work_ / "out1").size(), 2u);
}

// --- SIGINT and SIGTERM -------------------------------------------------------------------------

TEST_F(Faults, ASignalStopsTheBatchWithASummaryOfWhatIsDone) {
  for (int i = 1; i <= 4; ++i) {
    order("s", "s" + std::to_string(i), i, [](std::string& t) { replace_once(t, "max_iterations: 3}", "max_iterations: 40}"); });
  }
  ASSERT_EQ(pipegrasp("batch jobs/s --out reference --cache off"), 0) << stderr_of();
  const json reference = without_volatile(load("reference/summary.json"));
  for (const int signal_number : {SIGINT, SIGTERM}) {
    const std::string out = signal_number == SIGINT ? "int" : "term";
    const std::string command = "cd '" + work_.string() + "' && exec " + binary() + " batch jobs/s --cache off --out " +
                                out + " >" + out + ".stdout 2>" + out + ".stderr";
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Signalled once the first order is done, while the second runs.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (read_file(work_ / (out + ".stderr")).find("[1/4]") == std::string::npos &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_EQ(::kill(pid, signal_number), 0);
    int raw = 0;
    ASSERT_EQ(::waitpid(pid, &raw, 0), pid);
    ASSERT_TRUE(WIFEXITED(raw)) << "killed by signal " << WTERMSIG(raw);
    EXPECT_EQ(WEXITSTATUS(raw), 128 + signal_number) << stderr_of(out);
    EXPECT_HAS(stderr_of(out), "pipegrasp: batch: stopping");
    const json summary = load(out + "/summary.json");
    EXPECT_EQ(summary["exit_status"], 128 + signal_number);
    EXPECT_HAS(summary["outcome"].get<std::string>(),
               std::string("stopped by ") + (signal_number == SIGINT ? "SIGINT" : "SIGTERM"));
    ASSERT_EQ(summary["rows"].size(), 4u);
    EXPECT_EQ(summary["rows"][0]["status"], "ok");
    EXPECT_EQ(summary["rows"][3]["status"], "stopped");
    EXPECT_GE(summary["counts"]["stopped"].get<int>(), 2);
    EXPECT_TRUE(fs::exists(work_ / out / "summary.md"));
    EXPECT_TRUE(temporaries_below(work_ / out).empty());
    // Run again, it finishes what was left, to the same results.
    ASSERT_EQ(pipegrasp("batch jobs/s --cache off --out " + out), 0) << stderr_of();
    EXPECT_EQ(without_volatile(load(out + "/summary.json")), reference);
  }
}

}  // namespace

// The archive (libs/archive, soilbin-archive) under concurrency and faults:
//  - several processes adding sessions at once all land (the second writer waits for the first);
//  - a writer that cannot get the lock within --wait-s is refused with a message that says why,
//    and changes nothing; readers still read meanwhile;
//  - soilbin-archive add killed with SIGKILL at random points (many trials, counted): the archive
//    always opens read-only and passes SQLite's integrity check, and the session is either all
//    in (identical to an uninterrupted add) or not in at all;
//  - a full disk (a small tmpfs; and a file-size limit where mounting is not allowed) gives a
//    clear error, and the archive is intact and usable once there is space again.
// SOILBIN_KILL_TRIALS raises the number of kill trials (benchmarks/archive/kill_trials.sh).
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/sha256.h"
#include "test_util.h"

namespace soilbin {
namespace {

namespace fs = std::filesystem;
using testing::BinaryPath;
using testing::RunCommand;
using testing::SampleDataPath;
using testing::ScratchDir;

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }

// A log file's text ("" when there is none).
std::string Log(const fs::path& p) {
  auto t = ReadFileToString(p);
  return t.ok() ? *t : std::string();
}
std::string Tool() { return Q(BinaryPath("soilbin-archive")); }

// A copy of sample_data/archive_example/ under another session id (provenance updated).
fs::path MakeSession(const fs::path& dir, const std::string& id) {
  const fs::path to = dir / id;
  fs::copy(SampleDataPath("archive_example"), to, fs::copy_options::recursive);
  std::string yaml = ReadFileToString(to / "session.yaml").value();
  const std::string old_sha = Sha256Hex(yaml);
  const std::string from = "id: 2025-06-12-bayer-shank";
  yaml.replace(yaml.find(from), from.size(), "id: " + id);
  SOILBIN_CHECK(WriteFileAtomically(to / "session.yaml", yaml).ok());
  std::string prov = ReadFileToString(to / "provenance.json").value();
  for (auto p = prov.find(old_sha); p != std::string::npos; p = prov.find(old_sha))
    prov.replace(p, old_sha.size(), Sha256Hex(yaml));
  SOILBIN_CHECK(WriteFileAtomically(to / "provenance.json", prov).ok());
  return to;
}

// `show ID --format json` without the time it was added: equal for equal content.
std::string Show(const fs::path& db, const std::string& id, int* rc = nullptr) {
  std::string out;
  const int r = RunCommand(Tool() + " show " + id + " --format json -q --archive " + Q(db), &out);
  if (rc) *rc = r;
  return std::regex_replace(out, std::regex(R"("added_at": *"[^"]*")"), "");
}

std::string List(const fs::path& db, int* rc) {
  std::string out;
  *rc = RunCommand(Tool() + " list --format csv -q --archive " + Q(db), &out);
  return std::regex_replace(out, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"), "T");
}

// SQLite's own check of every page, index and constraint, opened read-only.
std::string IntegrityCheck(const fs::path& db) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return "cannot open";
  }
  std::string result;
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(h, "PRAGMA integrity_check", -1, &st, nullptr);
  while (sqlite3_step(st) == SQLITE_ROW)
    result += reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  if (result.empty()) result = sqlite3_errmsg(h);
  sqlite3_finalize(st);
  sqlite3_close(h);
  return result;
}

// soilbin-archive with `args`, started without waiting; its output goes to `log`.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  return testing::SpawnTool("soilbin-archive", args, log);
}
using testing::WaitChild;

// `soilbin-archive add FOLDER --archive DB` run to its end: the set-up of most tests.
::testing::AssertionResult Add(const fs::path& db, const fs::path& folder) {
  std::string out;
  const int rc = RunCommand(Tool() + " add " + Q(folder) + " -q --archive " + Q(db), &out);
  if (rc == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "add " << folder << ": exit " << rc << "\n" << out;
}

TEST(ArchiveFaultsTest, FourProcessesAddingAtOnceAllLand) {
  ScratchDir dir;
  const fs::path db = dir / "lab.sqlite";
  std::vector<std::string> ids = {"s-a", "s-b", "s-c", "s-d"};
  std::vector<pid_t> pids;
  for (const auto& id : ids) {
    const fs::path folder = MakeSession(dir.path(), id);
    pids.push_back(Spawn({"add", folder.string(), "--archive", db.string()}, dir / (id + ".log")));
    ASSERT_GT(pids.back(), 0);
  }
  for (std::size_t i = 0; i < ids.size(); ++i)
    EXPECT_EQ(WaitChild(pids[i]), 0) << Log(dir / (ids[i] + ".log"));
  int rc = 0;
  const std::string list = List(db, &rc);
  ASSERT_EQ(rc, 0) << list;
  for (const auto& id : ids) EXPECT_NE(list.find(id), std::string::npos) << list;
  EXPECT_EQ(IntegrityCheck(db), "ok");
  // Each is complete: the same content as the same session added alone.
  const fs::path alone = dir / "alone.sqlite";
  ASSERT_TRUE(Add(alone, dir / "s-c"));
  EXPECT_EQ(Show(db, "s-c"), Show(alone, "s-c"));
}

// Another process holds the write lock (an open transaction): a writer waits --wait-s, then is
// refused with the reason and changes nothing; a reader is not blocked by it.
TEST(ArchiveFaultsTest, AWriterPastTheWaitIsRefusedAndChangesNothing) {
  ScratchDir dir;
  const fs::path db = dir / "lab.sqlite";
  std::string out;
  ASSERT_TRUE(Add(db, MakeSession(dir.path(), "first")));
  int rc = 0;
  const std::string before = List(db, &rc);
  sqlite3* holder = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &holder), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(holder, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(RunCommand(Tool() + " add " + Q(MakeSession(dir.path(), "second")) +
                           " --wait-s 0.5 --archive " + Q(db),
                       &out),
            1)
      << out;
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(waited, 0.5);
  EXPECT_NE(out.find("another process is writing to the archive"), std::string::npos) << out;
  EXPECT_NE(out.find("nothing was changed"), std::string::npos) << out;
  EXPECT_EQ(List(db, &rc), before);  // A reader reads while the lock is held.
  EXPECT_EQ(rc, 0);
  sqlite3_exec(holder, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(holder);
  EXPECT_EQ(List(db, &rc), before);
  // Once the lock is released a writer waiting for it gets through.
  ASSERT_EQ(sqlite3_open(db.c_str(), &holder), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(holder, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  const pid_t pid =
      Spawn({"add", (dir / "second").string(), "--wait-s", "20", "--archive", db.string()},
            dir / "second.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  sqlite3_exec(holder, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_close(holder);
  EXPECT_EQ(WaitChild(pid), 0) << Log(dir / "second.log");
  EXPECT_NE(List(db, &rc).find("second"), std::string::npos);
}

int KillTrials() {
  const char* env = std::getenv("SOILBIN_KILL_TRIALS");
  return env && std::atoi(env) > 0 ? std::atoi(env) : 30;
}

// SIGKILL at random points of an add, many times: never half a session, never unreadable.
TEST(ArchiveFaultsTest, KillNineAtRandomPointsNeverLeavesHalfASession) {
  ScratchDir dir;
  const fs::path base = dir / "base.sqlite";
  const fs::path folder = MakeSession(dir.path(), "killed");
  ASSERT_TRUE(Add(base, MakeSession(dir.path(), "kept")));
  int rc = 0;
  const std::string base_list = List(base, &rc);
  // The reference: the session added without interruption; and how long an add takes.
  const fs::path ref = dir / "ref.sqlite";
  double add_s = 0;
  for (int i = 0; i < 3; ++i) {
    fs::copy_file(base, ref, fs::copy_options::overwrite_existing);
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid =
        Spawn({"add", folder.string(), "-q", "--archive", ref.string()}, dir / "ref.log");
    ASSERT_EQ(WaitChild(pid), 0) << Log(dir / "ref.log");
    add_s = std::max(add_s,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const std::string reference = Show(ref, "killed");
  ASSERT_NE(reference.find("killed"), std::string::npos) << reference;
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> delay(0.0, 2.0 * add_s);
  const int trials = KillTrials();
  int killed = 0, finished = 0, in = 0, absent = 0, hot_journal = 0;
  const fs::path db = dir / "trial.sqlite";
  for (int t = 0; t < trials; ++t) {
    fs::remove(db.string() + "-journal");
    fs::copy_file(base, db, fs::copy_options::overwrite_existing);
    const pid_t pid =
        Spawn({"add", folder.string(), "-q", "--archive", db.string()}, dir / "t.log");
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay(rng)));
    ::kill(pid, SIGKILL);
    bool signalled = false;
    const int code = WaitChild(pid, &signalled);
    (signalled ? killed : finished) += 1;
    if (!signalled) {
      ASSERT_EQ(code, 0) << Log(dir / "t.log");
    }
    if (fs::exists(db.string() + "-journal") && fs::file_size(db.string() + "-journal") > 0)
      ++hot_journal;
    // First access read-only, as `list` or soilbin-validate would after the crash.
    const std::string list = List(db, &rc);
    ASSERT_EQ(rc, 0) << "trial " << t << ": the archive does not open read-only\n" << list;
    ASSERT_EQ(IntegrityCheck(db), "ok") << "trial " << t;
    if (list.find("killed") == std::string::npos) {
      ++absent;
      EXPECT_EQ(list, base_list) << "trial " << t;
    } else {
      ++in;
      EXPECT_EQ(Show(db, "killed"), reference) << "trial " << t << ": half a session";
    }
  }
  std::printf(
      "kill -9 trials: %d (add takes %.3f s; killed mid-add %d, finished first %d; hot journal "
      "left %d); afterwards the session was in completely %d times, absent %d times, partial 0\n",
      trials, add_s, killed, finished, hot_journal, in, absent);
  EXPECT_EQ(in + absent, trials);
}

// Mounts a tmpfs of `kib` KiB at `dir` for the test's lifetime (needs root; else mounted()
// is false).
class SmallDisk {
 public:
  SmallDisk(const fs::path& dir, int kib) : dir_(dir) {
    fs::create_directories(dir);
    const std::string opts = "size=" + std::to_string(kib) + "k";
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

// Fills the file system of `dir` with one file until no byte more fits.
void Fill(const fs::path& file) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::vector<char> block(4096, 'x');
  while (std::fwrite(block.data(), 1, block.size(), f) == block.size() && std::fflush(f) == 0) {
  }
  while (std::fwrite(block.data(), 1, 1, f) == 1 && std::fflush(f) == 0) {
  }
  std::fclose(f);
}

TEST(ArchiveFaultsTest, FullDiskGivesAClearErrorAndAnIntactArchive) {
  ScratchDir dir;
  SmallDisk disk(dir / "disk", 1024);
  if (!disk.mounted())
    GTEST_SKIP() << "mounting a tmpfs needs root (the file-size test below runs)";
  const fs::path db = dir / "disk/lab.sqlite";
  std::string out;
  ASSERT_TRUE(Add(db, MakeSession(dir.path(), "first")));
  int rc = 0;
  const std::string before = List(db, &rc);
  const std::string first = Show(db, "first");
  Fill(dir / "disk/filler");
  EXPECT_EQ(
      RunCommand(Tool() + " add " + Q(MakeSession(dir.path(), "second")) + " --archive " + Q(db),
                 &out),
      1)
      << out;
  EXPECT_TRUE(std::regex_search(out, std::regex("lab\\.sqlite.*full.*nothing was changed"))) << out;
  fs::remove(dir / "disk/filler");
  EXPECT_EQ(List(db, &rc), before);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(IntegrityCheck(db), "ok");
  EXPECT_EQ(Show(db, "first"), first);
  EXPECT_TRUE(Add(db, dir / "second"));
}

// The same without a mount: the add runs under a file-size limit at the archive's current size,
// so every write that would grow a file fails (as on a full disk).
TEST(ArchiveFaultsTest, FileSizeLimitGivesAClearErrorAndAnIntactArchive) {
  ScratchDir dir;
  const fs::path db = dir / "lab.sqlite";
  ASSERT_TRUE(Add(db, MakeSession(dir.path(), "first")));
  int rc = 0;
  const std::string before = List(db, &rc);
  const fs::path folder = MakeSession(dir.path(), "second");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const rlim_t limit = static_cast<rlim_t>(fs::file_size(db));
    const rlimit rl{limit, limit};
    ::signal(SIGXFSZ, SIG_IGN);
    ::setrlimit(RLIMIT_FSIZE, &rl);
    const std::string log = (dir / "limited.log").string();
    std::freopen(log.c_str(), "w", stderr);
    std::freopen(log.c_str(), "a", stdout);
    const std::string tool = BinaryPath("soilbin-archive").string();
    ::execl(tool.c_str(), tool.c_str(), "add", folder.c_str(), "--archive", db.c_str(),
            static_cast<char*>(nullptr));
    _exit(127);
  }
  EXPECT_EQ(WaitChild(pid), 1);
  const std::string log = Log(dir / "limited.log");
  EXPECT_TRUE(std::regex_search(log, std::regex("lab\\.sqlite.*nothing was changed"))) << log;
  EXPECT_EQ(List(db, &rc), before);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(IntegrityCheck(db), "ok");
}

}  // namespace
}  // namespace soilbin

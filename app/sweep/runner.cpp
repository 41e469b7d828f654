#include "sticky/sweep/runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sticky/core/error.h"
#include "sticky/io/files.h"
#include "sticky/io/outputs.h"
#include "sticky/io/trajectory.h"

extern char** environ;

namespace sticky::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// the children running now, for the interrupt's thread to stop
struct Children {
  std::mutex m;
  std::vector<pid_t> pids;
  std::atomic<bool> interrupted{false};
};

Children& Running() {
  static Children c;
  return c;
}

// stops every child: SIGTERM (each removes its own temporaries), SIGKILL after a grace period
void StopChildren() {
  Children& c = Running();
  c.interrupted = true;
  std::vector<pid_t> pids;
  {
    const std::lock_guard lock(c.m);
    pids = c.pids;
  }
  for (const pid_t p : pids) ::kill(p, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  for (const pid_t p : pids) {
    while (::kill(p, 0) == 0 && Clock::now() < deadline) {
      int status = 0;
      if (::waitpid(p, &status, WNOHANG) == p) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(p, SIGKILL);
  }
}

// one lock byte per run in DIR/.lock (fcntl record locks: released when the process ends,
// however it ends, and not inherited by the children)
class RunLocks {
 public:
  explicit RunLocks(const std::string& dir) {
    const std::string path = dir + "/.lock";
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw io::InputError("--out " + dir + ": cannot open its lock file: " + std::strerror(errno));
  }
  ~RunLocks() { ::close(fd_); }
  RunLocks(const RunLocks&) = delete;
  RunLocks& operator=(const RunLocks&) = delete;
  bool TryLock(size_t index) { return Set(index, F_WRLCK); }
  void Unlock(size_t index) { Set(index, F_UNLCK); }

 private:
  bool Set(size_t index, short type) {
    struct flock l {};
    l.l_type = type;
    l.l_whence = SEEK_SET;
    l.l_start = static_cast<off_t>(index);
    l.l_len = 1;
    return ::fcntl(fd_, F_SETLK, &l) == 0;
  }
  int fd_ = -1;
};

// a run being played: its child, its temporary folder
struct Child {
  const Run* run = nullptr;
  std::string temp;
};

pid_t Spawn(const std::string& program, const std::vector<std::string>& args,
            const std::string& out_path, const std::string& err_path) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // the child starts with no signal blocked (ours are, for the interrupt's thread)
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> argv;
  std::string name = program;
  argv.push_back(name.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, program.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw core::Error("cannot start " + program + ": " + std::strerror(rc));
  return pid;
}

// the last line of a failed run's stderr that says something
std::string LastLine(const std::string& text) {
  size_t end = text.size();
  while (end > 0) {
    const size_t start = text.rfind('\n', end - 1);
    const size_t from = start == std::string::npos ? 0 : start + 1;
    std::string line = text.substr(from, end - from);
    if (line.find_first_not_of(" \t\r") != std::string::npos) return line;
    if (start == std::string::npos) break;
    end = start;
  }
  return "";
}

// an end by an interrupt is not the run's failure: the run stays to be played again
bool Interrupted(int status) {
  if (WIFSIGNALED(status)) {
    const int s = WTERMSIG(status);
    return s == SIGINT || s == SIGTERM || s == SIGHUP;
  }
  const int c = WEXITSTATUS(status);
  return c == 128 + SIGINT || c == 128 + SIGTERM || c == 128 + SIGHUP;
}

std::string Failure(int status, const std::string& temp) {
  if (WIFSIGNALED(status)) {
    const int s = WTERMSIG(status);
    return std::string("killed by signal ") + std::to_string(s) + " (" + strsignal(s) + ")";
  }
  const int c = WEXITSTATUS(status);
  const std::string line = LastLine(ReadText(temp + "/stderr.txt"));
  return "exit code " + std::to_string(c) + (line.empty() ? "" : ": " + line);
}

std::string Duration(double s) {
  char b[32];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s) / 3600,
                  static_cast<int>(s) / 60 % 60);
  return b;
}

}  // namespace

std::string RunFolder(const std::string& dir, const Run& run) {
  return dir + "/runs/" + run.id;
}

RunRecord ReadRun(const std::string& dir, const Run& run) {
  RunRecord r;
  const fs::path folder = RunFolder(dir, run);
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return r;
  r.recorded = true;
  if (fs::exists(folder / "error.txt", ec)) {
    r.error = io::Excerpt(LastLine(ReadText(folder / "error.txt")), 300);
    if (r.error.empty()) r.error = "failed";
    return r;
  }
  try {
    r.summary = nlohmann::json::parse(ReadText(folder / "summary.json"));
    r.ok = r.summary.is_object();
  } catch (const nlohmann::json::exception&) {
  }
  if (!r.ok) r.error = "its summary.json is missing or unreadable";
  return r;
}

ShardOutcome RunShard(const Spec& spec, const std::vector<Run>& runs, const ShardOptions& opt) {
  fs::create_directories(opt.dir + "/runs");
  RunLocks locks(opt.dir);
  ShardOutcome out;
  std::vector<const Run*> todo;
  for (const Run& r : runs) {
    if (static_cast<int>(r.index % static_cast<size_t>(opt.shards)) != opt.shard) continue;
    ++out.mine;
    todo.push_back(&r);
  }
  // the temporaries in runs/, listed once (a listing per run would cost the square of the
  // runs): each is removed once its run's lock is ours, when it can only be a dead run's
  std::map<std::string, std::vector<fs::path>> temps;
  {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(opt.dir + "/runs", ec)) {
      const std::string name = e.path().filename().string();
      const size_t at = name.find(".tmp-");
      if (at != std::string::npos) temps[name.substr(0, at)].push_back(e.path());
    }
  }
  io::OnInterrupt(StopChildren);
  std::map<pid_t, Child> running;
  size_t next = 0;
  const Clock::time_point began = Clock::now();
  const bool tty = ::isatty(2);
  auto progress = [&](bool last) {
    if (opt.quiet) return;
    const size_t done = out.recorded + out.played;
    const size_t left = out.mine - done - out.elsewhere - out.stopped;
    std::string eta;
    const double elapsed = std::chrono::duration<double>(Clock::now() - began).count();
    if (out.played > 0 && left > 0)
      eta = ", about " + Duration(elapsed / out.played * left) + " left";
    std::fprintf(stderr, "%ssweep: %zu/%zu runs done, %zu failed, %zu running%s%s%s",
                 tty ? "\r\033[K" : "", done, out.mine, out.failed, running.size(),
                 out.elsewhere ? (", " + std::to_string(out.elsewhere) + " elsewhere").c_str() : "",
                 eta.c_str(), tty && !last ? "" : "\n");
    std::fflush(stderr);
  };

  auto start_next = [&]() -> bool {
    while (next < todo.size()) {
      const Run& r = *todo[next++];
      if (!locks.TryLock(r.index)) {
        ++out.elsewhere;
        continue;
      }
      const std::string folder = RunFolder(opt.dir, r);
      std::error_code ec;
      if (const auto it = temps.find(r.id); it != temps.end())
        for (const fs::path& t : it->second) fs::remove_all(t, ec);
      const RunRecord rec = ReadRun(opt.dir, r);
      if (rec.recorded && (rec.ok || !opt.retry_failed)) {
        ++out.recorded;
        locks.Unlock(r.index);
        continue;
      }
      if (rec.recorded) fs::remove_all(folder, ec);
      const std::string temp = io::TemporaryName(folder);
      fs::create_directories(temp);
      io::RegisterTemporary(temp);
      const std::string stdout_name = spec.mode == Mode::kPlay ? "/stdout.txt" : "/summary.json";
      Child c{&r, temp};
      const std::lock_guard lock(Running().m);
      const pid_t pid =
          Spawn(opt.program, RunArgs(spec, r, temp), temp + stdout_name, temp + "/stderr.txt");
      Running().pids.push_back(pid);
      running.emplace(pid, c);
      return true;
    }
    return false;
  };

  while (!Running().interrupted) {
    while (static_cast<int>(running.size()) < opt.jobs && start_next()) {
    }
    if (running.empty()) break;
    progress(false);
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Child c = it->second;
    running.erase(it);
    {
      const std::lock_guard lock(Running().m);
      auto& p = Running().pids;
      p.erase(std::remove(p.begin(), p.end(), pid), p.end());
    }
    const auto guard = io::LockTemporaries();
    if (Running().interrupted) break;
    const std::string folder = RunFolder(opt.dir, *c.run);
    std::error_code ec;
    if (Interrupted(status)) {
      // stopped from outside (a job's cancel signals every process): played again later
      fs::remove_all(c.temp, ec);
      io::ForgetTemporary(c.temp);
      locks.Unlock(c.run->index);
      ++out.stopped;
      continue;
    }
    bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    std::string why;
    if (ok) {
      try {
        ok = nlohmann::json::parse(ReadText(c.temp + "/summary.json")).is_object();
      } catch (const nlohmann::json::exception&) {
        ok = false;
      }
      if (!ok) why = "exit code 0 but no readable summary.json";
    } else {
      why = Failure(status, c.temp);
    }
    if (!ok) {
      io::WriteFileAtomic(c.temp + "/error.txt", io::Excerpt(why, 300) + "\n");
      ++out.failed;
    }
    fs::rename(c.temp, folder, ec);
    if (ec) throw io::OutputError("cannot record run " + c.run->id + ": " + ec.message());
    io::ForgetTemporary(c.temp);
    locks.Unlock(c.run->index);
    ++out.played;
  }
  // the interrupt's thread ends the process once it has removed the temporaries
  while (Running().interrupted) std::this_thread::sleep_for(std::chrono::seconds(1));
  progress(true);
  io::OnInterrupt(nullptr);
  return out;
}

}  // namespace sticky::sweep

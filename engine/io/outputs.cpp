#include "sticky/io/outputs.h"

#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "sticky/io/files.h"

namespace sticky::io {
namespace {

namespace fs = std::filesystem;

std::recursive_mutex& TempMutex() {
  static std::recursive_mutex m;
  return m;
}

std::function<void()>& Hook() {
  static std::function<void()> h;
  return h;
}

std::vector<std::string>& Temps() {
  static std::vector<std::string> t;
  return t;
}

// removes a file or a folder; a folder another thread writes into is tried again
void RemoveAll(const std::string& path) {
  for (int i = 0; i < 3; ++i) {
    std::error_code ec;
    fs::remove_all(path, ec);
    if (!ec) return;
  }
}

// the process id a temporary's suffix names (BASE.tmp-PID or BASE.tmp.PID; any BASE when
// base is empty), or 0
pid_t SuffixPid(const std::string& name, const std::string& base) {
  for (const char* sep : {".tmp-", ".tmp."}) {
    const size_t at = base.empty() ? name.rfind(sep) : base.size();
    if (at == std::string::npos || at == 0 || name.size() <= at + 5 ||
        name.compare(0, at, base.empty() ? name.substr(0, at) : base) != 0 ||
        name.compare(at, 5, sep) != 0)
      continue;
    const std::string digits = name.substr(at + 5);
    if (digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) continue;
    return static_cast<pid_t>(std::stol(digits));
  }
  return 0;
}

// removes the entries of folder that are temporaries of base (any, for "") of dead runs
int RemoveStale(const fs::path& folder, const std::string& base) {
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) return 0;
  std::vector<std::string> stale;
  for (const auto& e : it) {
    const pid_t pid = SuffixPid(e.path().filename().string(), base);
    if (pid <= 0 || pid == ::getpid()) continue;
    // a live process's temporary is its own; only a dead run's is removed
    if (::kill(pid, 0) == 0 || errno != ESRCH) continue;
    stale.push_back(e.path().string());
  }
  for (const auto& s : stale) RemoveAll(s);
  return static_cast<int>(stale.size());
}

const char* SignalName(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "SIGHUP";
  }
}

std::string Resolved(const std::string& path, const std::string& option) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  if (ec) throw InputError(option + " " + path + ": " + ec.message());
  const fs::path key = fs::weakly_canonical(abs, ec);
  if (ec) throw InputError(option + " " + path + ": " + ec.message());
  return key.lexically_normal().string();
}

bool Inside(const std::string& child, const std::string& folder) {
  return child.size() > folder.size() && child.compare(0, folder.size(), folder) == 0 &&
         child[folder.size()] == '/';
}

}  // namespace

std::string TemporaryName(const std::string& path) {
  return path + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
}

void RegisterTemporary(const std::string& path) {
  const std::lock_guard lock(TempMutex());
  Temps().push_back(path);
}

void ForgetTemporary(const std::string& path) {
  const std::lock_guard lock(TempMutex());
  auto& t = Temps();
  t.erase(std::remove(t.begin(), t.end(), path), t.end());
}

std::unique_lock<std::recursive_mutex> LockTemporaries() {
  return std::unique_lock(TempMutex());
}

void CommitAll(std::initializer_list<Output*> outputs) {
  for (Output* o : outputs)
    if (o) o->Finish();
  const auto lock = LockTemporaries();
  for (Output* o : outputs)
    if (o) o->Rename();
}

void HandleInterrupts(const std::string& program) {
  // the signals go to one thread of ours, which may then take locks and remove folders (a
  // handler could not); every thread started later inherits the blocked mask
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set, program] {
    int sig = 0;
    while (sigwait(&set, &sig) != 0) {
    }
    std::function<void()> hook;
    {
      const std::lock_guard lock(TempMutex());
      hook = Hook();
    }
    if (hook) hook();
    // holding the lock to the end: no rename of a group starts, none is left half-done
    const std::lock_guard lock(TempMutex());
    for (const std::string& p : Temps()) RemoveAll(p);
    std::fprintf(stderr, "%s: stopped by %s; earlier outputs are as they were\n", program.c_str(),
                 SignalName(sig));
    std::fflush(stderr);
    std::_Exit(128 + sig);
  }).detach();
}

void OnInterrupt(std::function<void()> hook) {
  const std::lock_guard lock(TempMutex());
  Hook() = std::move(hook);
}

int RemoveStaleTemporaries(const std::string& path) {
  const fs::path p(path);
  const std::string base = p.filename().string();
  if (base.empty()) return 0;
  return RemoveStale(p.has_parent_path() ? p.parent_path() : fs::path("."), base);
}

void OutputPlan::Add(const std::string& path, const std::string& option, Kind kind) {
  entries_.push_back({path, option, kind});
}

void OutputPlan::Check() const {
  std::vector<std::string> keys;
  for (const Entry& e : entries_) {
    const std::string what = e.option + " " + Excerpt(e.path, 200);
    if (e.path.empty()) throw InputError(e.option + ": the name is empty");
    if (e.path.size() > PATH_MAX / 2) throw InputError(what + ": the path is too long");
    for (const auto& part : fs::path(e.path))
      if (part.string().size() > NAME_MAX)
        throw InputError(what + ": a name in the path is longer than " + std::to_string(NAME_MAX) +
                         " bytes");
    keys.push_back(Resolved(e.path, e.option));
  }
  // two outputs on one file first: that is the mistake to name, not what follows from it
  for (size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    for (size_t j = 0; j < i; ++j) {
      if (keys[j] == keys[i])
        throw InputError(entries_[j].option + " and " + e.option + " name the same file " +
                         keys[i]);
      const bool i_in_j = entries_[j].kind == Kind::kReplaced && Inside(keys[i], keys[j]);
      const bool j_in_i = e.kind == Kind::kReplaced && Inside(keys[j], keys[i]);
      if (i_in_j || j_in_i)
        throw InputError(
            (i_in_j ? e.option + " " + e.path : entries_[j].option + " " + entries_[j].path) +
            " is inside the folder " + (i_in_j ? entries_[j].option : e.option) + " replaces");
    }
  }
  for (size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    const std::string what = e.option + " " + Excerpt(e.path, 200);
    std::error_code ec;
    const auto st = fs::status(keys[i], ec);
    const bool exists = fs::exists(st);
    if (e.kind == Kind::kFile) {
      if (fs::is_directory(st)) throw InputError(what + ": is a folder");
      // a rename over a device or a pipe would replace it: never write there
      if (exists && !fs::is_regular_file(st)) throw InputError(what + ": is not a regular file");
    } else if (exists && !fs::is_directory(st)) {
      throw InputError(what + ": is a file, not a folder");
    }
    // the folder it goes in: one the run makes, or one that exists and can be written
    const std::string parent = fs::path(keys[i]).parent_path().string();
    bool made = false;
    for (size_t j = 0; j < entries_.size(); ++j)
      made = made || (j != i && entries_[j].kind == Kind::kFolder && keys[j] == parent);
    if (!made) {
      if (fs::exists(parent, ec) && !fs::is_directory(parent, ec))
        throw InputError(what + ": " + parent + " is a file, not a folder");
      if (!fs::is_directory(parent, ec)) throw InputError(what + ": no such folder " + parent);
      if (::access(parent.c_str(), W_OK) != 0)
        throw InputError(what + ": cannot write in " + parent + " (" + std::strerror(errno) + ")");
    }
  }
  // what dead runs left: of each output, and anything in a folder the run writes in
  for (const Entry& e : entries_) {
    RemoveStaleTemporaries(e.path);
    if (e.kind == Kind::kFolder) RemoveStale(e.path, "");
  }
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  tmp_ = TemporaryName(path_);
  RegisterTemporary(tmp_);
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) {
    const std::string why = std::strerror(errno);
    ForgetTemporary(tmp_);
    throw OutputError(path_ + ": cannot write its temporary " + tmp_ + " (" + why + ")");
  }
}

AtomicFile::~AtomicFile() {
  if (f_) std::fclose(f_);
  if (!tmp_.empty()) {
    std::remove(tmp_.c_str());
    ForgetTemporary(tmp_);
  }
}

void AtomicFile::Write(std::string_view data) {
  if (f_ && !data.empty() && std::fwrite(data.data(), 1, data.size(), f_) != data.size() &&
      !failed_) {
    failed_ = true;
    errno_ = errno;
  }
}

void AtomicFile::Commit() {
  Finish();
  Rename();
}

void AtomicFile::Finish() {
  if (!f_) throw OutputError(path_ + ": already finished");
  const bool ok = !failed_ && std::fflush(f_) == 0;
  if (!ok && !failed_) errno_ = errno;
  const bool closed = std::fclose(f_) == 0;
  if (ok && !closed) errno_ = errno;
  f_ = nullptr;
  if (!ok || !closed) throw OutputError(path_ + ": write failed (" + std::strerror(errno_) + ")");
}

void AtomicFile::Rename() {
  if (f_ || tmp_.empty()) throw OutputError(path_ + ": not finished, or renamed already");
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw OutputError(path_ + ": cannot rename into place: " + ec.message());
  ForgetTemporary(tmp_);
  tmp_.clear();
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.Write(content);
  f.Commit();
}

}  // namespace sticky::io

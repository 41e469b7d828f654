// The outputs of a run as one transaction: declared and checked before any work, written
// under temporaries, renamed into place only once every write succeeded, and never left
// half-made by an interrupt or a killed run.
#pragma once

#include <cstdio>
#include <functional>
#include <initializer_list>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "sticky/core/error.h"

namespace sticky::io {

/// An output that cannot be written: the message names the file and the reason.
class OutputError : public core::Error {
 public:
  using core::Error::Error;
};

/// The temporary a run writes `path` under: path + ".tmp-" + its process id.
std::string TemporaryName(const std::string& path);

/// Temporaries of this process (files or folders), removed if an interrupt ends the run.
void RegisterTemporary(const std::string& path);
void ForgetTemporary(const std::string& path);
/// Held across a group of renames, so that an interrupt comes before the group or after it.
std::unique_lock<std::recursive_mutex> LockTemporaries();

/// One output of a run's transaction: Finish() checks every write went through (throwing
/// OutputError, the path untouched), Rename() moves it into place.
class Output {
 public:
  virtual ~Output() = default;
  virtual void Finish() = 0;
  virtual void Rename() = 0;
};

/// The transaction's end: every output finished (a full disk shows here, before anything is
/// replaced), then all renamed under LockTemporaries(), so an interrupt comes before the
/// renames or after them. Null entries are skipped.
void CommitAll(std::initializer_list<Output*> outputs);

/// From now on SIGINT, SIGTERM and SIGHUP remove this process's temporaries and end it with
/// one line on stderr and exit code 130, 143 or 129. Call once, before any other thread.
void HandleInterrupts(const std::string& program);

/// Called on the interrupt's thread, before the temporaries go, once a signal has come (a
/// sweep ends its runs there); null clears it. Set it before the processes it stops exist.
void OnInterrupt(std::function<void()> hook);

/// Removes what runs no longer alive left of `path` (path.tmp-PID and path.tmp.PID, files or
/// folders, whose PID is no live process); returns how many.
int RemoveStaleTemporaries(const std::string& path);

/// The outputs of one run, declared before any work. Check() throws InputError for two that
/// are one file once folders and links are resolved (or a file inside a folder output), one
/// that is a folder where a file is meant (or a file where a folder is), a name too long, a
/// folder that does not exist or cannot be written. It creates nothing; it removes the
/// temporaries that dead runs left of each output, and all those in a kFolder output.
class OutputPlan {
 public:
  enum class Kind {
    kFile,      // a file written whole
    kFolder,    // a folder made if missing, holding other outputs (play's --out)
    kReplaced,  // a folder replaced whole (play's frames): nothing else may be inside it
  };
  /// `option` names the output in messages ("--save-memory").
  void Add(const std::string& path, const std::string& option, Kind kind = Kind::kFile);
  void Check() const;

 private:
  struct Entry {
    std::string path, option;
    Kind kind = Kind::kFile;
  };
  std::vector<Entry> entries_;
};

/// A file written under a temporary name (io::TemporaryName, registered for an interrupt to
/// remove) and renamed into place by Commit(); destroyed before its rename (an error on the
/// way) it removes the temporary and leaves path untouched. A run with several outputs
/// finishes them all, then renames them all (the outputs' transaction).
class AtomicFile : public Output {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile() override;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void Write(std::string_view data);
  /// Finish() then Rename().
  void Commit();
  /// Flushes and closes the temporary; throws OutputError (with the reason) if any
  /// write failed. The path is not touched yet.
  void Finish() override;
  /// Renames the finished temporary into place; throws OutputError on failure.
  void Rename() override;

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  bool failed_ = false;
  int errno_ = 0;  // why the first failed write failed
};

/// Writes content to path through a temporary file in the same folder and a rename, so that
/// a reader never sees a partial file and an existing file is replaced only on success.
void WriteFileAtomic(const std::string& path, const std::string& content);

}  // namespace sticky::io

// Running the sticky-hands program from an end-to-end test: stdout and stderr go to files in a
// folder of the test's own, the exit code comes back with them.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

extern char** environ;

namespace sticky::testing {

inline const std::filesystem::path& Program() {
  static const std::filesystem::path p = std::filesystem::path(STICKY_BIN_DIR) / "sticky-hands";
  return p;
}

struct RunResult {
  int rc = -1;
  std::string out, err;
};

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteFile(const std::filesystem::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
  ASSERT_TRUE(out.good()) << "cannot write " << p;
}

/// Ours as an environment, less the variables `env` (NAME=VALUE) replaces, then `env`.
inline std::vector<std::string> Environment(const std::vector<std::string>& env) {
  std::vector<std::string> out;
  for (char** e = environ; *e; ++e) {
    const std::string_view var(*e);
    bool replaced = false;
    for (const auto& v : env)
      if (const auto eq = v.find('=');
          eq != std::string::npos && var.substr(0, eq + 1) == v.substr(0, eq + 1))
        replaced = true;
    if (!replaced) out.emplace_back(var);
  }
  out.insert(out.end(), env.begin(), env.end());
  return out;
}

/// Runs sticky-hands with args; stdout and stderr go to files in io_dir. `env` entries
/// (NAME=VALUE) are added to the environment, replacing a variable of the same name. A run
/// that takes longer than 60 s is killed and fails the test. A `command` given is run instead,
/// whole (a shell that sets limits, then runs the program).
inline RunResult RunProgram(const std::filesystem::path& io_dir,
                            const std::vector<std::string>& args,
                            const std::vector<std::string>& env = {},
                            const std::vector<std::string>& command = {}) {
  static int counter = 0;
  const int n = ++counter;
  const std::string out_path = (io_dir / ("run" + std::to_string(n) + ".out")).string();
  const std::string err_path = (io_dir / ("run" + std::to_string(n) + ".err")).string();
  RunResult r;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all = {Program().string()};
  all.insert(all.end(), args.begin(), args.end());
  if (!command.empty()) all = command;
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  // the environment: ours, less the variables env replaces, then env
  std::vector<std::string> vars = Environment(env);
  std::vector<char*> envp;
  for (auto& v : vars) envp.push_back(v.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int e = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (e != 0) {
    ADD_FAILURE() << "cannot start " << Program() << ": " << std::strerror(e);
    return r;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (w < 0) {
      ADD_FAILURE() << "waitpid failed";
      return r;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << "sticky-hands did not finish within 60 s";
      return r;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadFile(out_path);
  r.err = ReadFile(err_path);
  return r;
}

/// The run for a failure message: its exit code and the start of its outputs.
inline std::string Describe(const RunResult& r) {
  return "exit " + std::to_string(r.rc) + "\n--- stdout:\n" + r.out.substr(0, 2000) +
         "\n--- stderr:\n" + r.err.substr(0, 2000);
}

/// A fixture with a fresh pair of folders per test, removed afterwards unless the test
/// failed: dir_ for the test's files, io_ for the program's stdout and stderr. The folders'
/// names start with `prefix` and name the test and the process.
class ProgramTest : public ::testing::Test {
 protected:
  explicit ProgramTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    const std::string tag = prefix_ + name + "_" + std::to_string(::getpid());
    dir_ = std::filesystem::temp_directory_path() / tag;
    io_ = std::filesystem::temp_directory_path() / (tag + "_io");
    std::filesystem::remove_all(dir_);
    std::filesystem::remove_all(io_);
    std::filesystem::create_directories(dir_);
    std::filesystem::create_directories(io_);
    ASSERT_TRUE(std::filesystem::exists(Program())) << Program() << " is not built";
  }
  void TearDown() override {
    if (HasFailure()) {
      std::cerr << "test files kept in " << dir_ << "\n";
      return;
    }
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
    std::filesystem::remove_all(io_, ec);
  }
  /// A path in the test's folder.
  std::string P(const std::string& name) const { return (dir_ / name).string(); }

  std::string prefix_;
  std::filesystem::path dir_, io_;
};

/// A refused run: exit 2, nothing on stdout, exactly one line on stderr naming each of
/// must_contain.
inline void ExpectOneLineError(const RunResult& r, const std::vector<std::string>& must_contain) {
  EXPECT_EQ(r.rc, 2) << Describe(r);
  EXPECT_TRUE(r.out.empty()) << "no output on failure\n" << Describe(r);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr must be one line\n"
                                                             << Describe(r);
  EXPECT_TRUE(!r.err.empty() && r.err.back() == '\n') << Describe(r);
  for (const auto& s : must_contain)
    EXPECT_NE(r.err.find(s), std::string::npos) << "stderr does not mention '" << s << "'\n"
                                                << Describe(r);
}

// a run started in the background: its pid and where its stderr goes
struct Background {
  pid_t pid = -1;
  std::string err;
};

inline Background Start(const std::filesystem::path& io, const std::vector<std::string>& args) {
  Background b;
  static int counter = 0;
  b.err = (io / ("bg" + std::to_string(++counter) + ".err")).string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, b.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all = {Program().string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> vars = Environment({});
  std::vector<char*> envp;
  for (auto& v : vars) envp.push_back(v.data());
  envp.push_back(nullptr);
  EXPECT_EQ(posix_spawn(&b.pid, argv[0], &fa, nullptr, argv.data(), envp.data()), 0);
  posix_spawn_file_actions_destroy(&fa);
  return b;
}

/// The exit code of a run started with Start (128 + the signal that ended it).
inline int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace sticky::testing

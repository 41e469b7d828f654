#include "sticky/sweep/slurm.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include "sticky/core/error.h"
#include "sticky/io/files.h"
#include "sticky/io/outputs.h"
#include "sticky/io/trajectory.h"

extern char** environ;

namespace sticky::sweep {
namespace {

std::string Header(const std::string& name, const std::string& output, const SlurmOptions& opt) {
  std::string s = "#!/bin/sh\n";
  s += "#SBATCH --job-name=" + name + "\n";
  s += "#SBATCH --output=" + output + "\n";
  s += "#SBATCH --cpus-per-task=1\n";
  if (!opt.partition.empty()) s += "#SBATCH --partition=" + opt.partition + "\n";
  if (!opt.time.empty()) s += "#SBATCH --time=" + opt.time + "\n";
  for (const std::string& a : opt.extra) s += "#SBATCH " + a + "\n";
  return s;
}

// runs sbatch with args; its stdout, or throws with its stderr's first line
// (on_id, when given, hears the id as soon as sbatch prints it: with --wait it ends later)
std::string Sbatch(const std::vector<std::string>& args, const std::string& log,
                   const std::function<void(const std::string&)>& on_id = {}) {
  int out[2];
  if (::pipe(out) != 0) throw core::Error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, "sbatch", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(out[1]);
  if (rc != 0) {
    ::close(out[0]);
    throw core::Error(std::string("--slurm: cannot run sbatch (is Slurm installed?): ") +
                      std::strerror(rc));
  }
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(out[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const bool had_line = text.find('\n') != std::string::npos;
    text.append(buf, static_cast<size_t>(n));
    if (on_id && !had_line && text.find('\n') != std::string::npos)
      on_id(text.substr(0, text.find_first_of(";\n")));
  }
  ::close(out[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string why = io::ReadInputFile(log, 1 << 20, "sbatch's log");
    const size_t last = why.find_last_not_of("\n");
    why = why.substr(0, last + 1);
    why = why.substr(why.rfind('\n') == std::string::npos ? 0 : why.rfind('\n') + 1);
    throw core::Error("--slurm: sbatch failed: " + io::Excerpt(why, 300) + " (log " + log + ")");
  }
  // --parsable prints "ID" or "ID;CLUSTER"
  const size_t end = text.find_first_of(";\n");
  return text.substr(0, end);
}

}  // namespace

std::string ShellQuote(const std::string& w) {
  std::string s = "'";
  for (const char c : w) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

std::string ArrayScript(const Spec& spec, const SlurmOptions& opt) {
  std::string s = Header("sticky-sweep", opt.dir + "/slurm/shard-%a.out", opt);
  s += "#SBATCH --array=0-";
  s += std::to_string(opt.tasks - 1);
  s += '\n';
  s += "# one shard of the sweep per task, one process each\nexec " + ShellQuote(opt.program);
  for (const std::string& a : SweepArgs(spec, opt.dir)) {
    s += ' ';
    s += ShellQuote(a);
  }
  s += " --shard \"$SLURM_ARRAY_TASK_ID/";
  s += std::to_string(opt.tasks);
  s += "\" --jobs 1 --no-collect\n";
  return s;
}

std::string CollectScript(const SlurmOptions& opt) {
  std::string s = Header("sticky-sweep-collect", opt.dir + "/slurm/collect.out", opt);
  s += "# results.csv, summary.md and the charts, once every shard has ended\nexec " +
       ShellQuote(opt.program) + " sweep --collect " + ShellQuote(opt.dir);
  if (!opt.rank_by.empty()) s += " --rank-by " + ShellQuote(opt.rank_by);
  return s + "\n";
}

std::pair<std::string, std::string> Submit(
    const Spec& spec, const SlurmOptions& opt, bool wait,
    const std::function<void(const std::string&, const std::string&)>& submitted) {
  const std::string folder = opt.dir + "/slurm";
  std::filesystem::create_directories(folder);
  io::WriteFileAtomic(folder + "/array.sh", ArrayScript(spec, opt));
  io::WriteFileAtomic(folder + "/collect.sh", CollectScript(opt));
  const std::string log = folder + "/sbatch.log";
  const std::string array = Sbatch({"sbatch", "--parsable", folder + "/array.sh"}, log);
  std::vector<std::string> c = {"sbatch", "--parsable", "--dependency=afterok:" + array,
                                "--kill-on-invalid-dep=yes"};
  if (wait) c.push_back("--wait");
  c.push_back(folder + "/collect.sh");
  bool told = false;
  const std::string collect = Sbatch(c, log, [&](const std::string& id) {
    told = true;
    if (submitted) submitted(array, id);
  });
  if (!told && submitted) submitted(array, collect);
  return {array, collect};
}

}  // namespace sticky::sweep

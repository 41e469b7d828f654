#include "sticky/app/learn_command.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "sticky/app/cli_common.h"
#include "sticky/io/outputs.h"
#include "sticky/io/trajectory.h"
#include "sticky/learning/evaluate.h"
#include "sticky/learning/learner.h"

namespace sticky::app {

namespace {

// the outputs, one transaction: checked before any work, renamed together at the end
void CheckLearnOutputs(const LearnOptions& opt) {
  io::OutputPlan plan;
  if (!opt.predictions.empty()) plan.Add(opt.predictions, "--predictions");
  if (!opt.generated.empty()) plan.Add(opt.generated, "--generated");
  if (!opt.save_memory.empty()) plan.Add(opt.save_memory, "--save-memory");
  plan.Check();
}

// the learner: a saved one, or fresh, with the parameters given
learning::Learner LearnerFor(const LearnOptions& opt) {
  if (opt.load_memory.empty())
    return learning::Learner(AssembleParams({}, opt.params_file, opt.sets));
  learning::Learner learner{learning::LearnerParams{}};
  learner.Load(opt.load_memory);
  const auto params = AssembleParams(learner.Params(), opt.params_file, opt.sets);
  // a parameter the loaded memory refuses is told with the file it came from
  try {
    learner.SetParams(params);
  } catch (const core::ParamError& e) {
    throw core::ParamError(std::string(e.what()) + " (loaded from " + opt.load_memory + ")");
  }
  return learner;
}

// the recording, its times scaled, recentred if asked, resampled at the learner's rate
io::Trajectory InputOf(const LearnOptions& opt) {
  io::Trajectory raw = io::ReadTrajectoryCsv(opt.input);
  for (double& t : raw.t) t *= opt.time_scale;
  if (opt.recenter.size() == 3) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : raw.p) mean += p;
    mean /= static_cast<double>(raw.p.size());
    const Eigen::Vector3d target(opt.recenter[0], opt.recenter[1], opt.recenter[2]);
    for (auto& p : raw.p) p += target - mean;
  }
  return io::Resample(raw, opt.rate, opt.input);
}

// every output is written under a temporary name, opened now (a bad path fails before any
// work) and renamed into place only when all of them are complete
struct LearnFiles {
  std::unique_ptr<io::AtomicFile> predictions, generated, memory;
};

LearnFiles OpenLearnFiles(const LearnOptions& opt) {
  LearnFiles f;
  if (!opt.predictions.empty()) {
    f.predictions = std::make_unique<io::AtomicFile>(opt.predictions);
    f.predictions->Write("step,t,h,x,y,z,matched\n");
  }
  if (!opt.generated.empty()) f.generated = std::make_unique<io::AtomicFile>(opt.generated);
  if (!opt.save_memory.empty()) f.memory = std::make_unique<io::AtomicFile>(opt.save_memory);
  return f;
}

// the horizons predicted and scored: the stream's own, up to --horizon
learning::StreamOptions StreamOptionsFor(const LearnOptions& opt) {
  learning::StreamOptions so;
  so.horizon = opt.horizon;
  std::erase_if(so.scored, [&](int h) { return h > opt.horizon; });
  so.time = true;
  return so;
}

// the input through the learner; each prediction a row of `out` when it is given, written in
// chunks
learning::StreamResult StreamInto(learning::Learner& learner, const io::Trajectory& input,
                                  const LearnOptions& opt, learning::StreamOptions so,
                                  io::AtomicFile* out) {
  const double dt = 1.0 / opt.rate;
  const double t0 = input.t.front();
  std::string rows;
  if (out) {
    so.on_prediction = [&](size_t step, int h, const learning::Prediction& p) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%zu,%.6f,%d,%.9g,%.9g,%.9g,%d\n", step,
                    t0 + static_cast<double>(step + static_cast<size_t>(h)) * dt, h, p.p.x(),
                    p.p.y(), p.p.z(), p.matched ? 1 : 0);
      rows += buf;
      if (rows.size() > (1u << 20)) {
        out->Write(rows);
        rows.clear();
      }
    };
  }
  learning::StreamResult res = learning::Stream(learner, input.p, so);
  if (out) out->Write(rows);
  return res;
}

// the Fig. 5 experiment: the learner's predictions fed back after the input, and how the
// second half of that path sits on the input
struct Generated {
  size_t samples = 0;
  learning::GenerationScore score;
};

Generated GenerateInto(learning::Learner& learner, const io::Trajectory& input,
                       const LearnOptions& opt, io::AtomicFile* out) {
  Generated g;
  if (!out) return g;
  const double dt = 1.0 / opt.rate;
  const auto count = static_cast<size_t>(std::llround(opt.generate * opt.rate));
  const auto gen = learning::Generate(learner, count);
  g.samples = gen.size();
  g.score = learning::ScoreGeneration(input.p, gen, gen.size() / 2);
  std::string text = "t,x,y,z\n";
  const double t_end = input.t.front() + static_cast<double>(input.size() - 1) * dt;
  for (size_t k = 0; k < gen.size(); ++k) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "%.6f,%.9g,%.9g,%.9g\n", t_end + static_cast<double>(k + 1) * dt,
                  gen[k].x(), gen[k].y(), gen[k].z());
    text += buf;
  }
  out->Write(text);
  return g;
}

// the summary printed on stdout
nlohmann::ordered_json LearnSummary(const learning::Learner& learner,
                                    const learning::StreamResult& res,
                                    const learning::StreamOptions& so, const LearnOptions& opt,
                                    const Generated& gen) {
  nlohmann::ordered_json j;
  const auto& st = learner.Stats();
  j["samples"] = res.samples;
  j["prototypes"] = learner.Memory().Size();
  j["matched_fraction"] = res.MatchedFraction();
  j["us_per_sample"] = {{"median", learning::Quantile(res.sample_us, 0.5)},
                        {"p99", learning::Quantile(res.sample_us, 0.99)}};
  j["memory_bytes"] = learner.MemoryBytes();
  nlohmann::ordered_json err = nlohmann::ordered_json::object();
  for (int h : so.scored)
    if (res.error_count.count(h) && res.error_count.at(h) > 0)
      err[std::to_string(h)] = res.MeanError(h);
  j["error_m"] = err;
  j["variant"] = learner.Params().Get("variant");
  j["inserted"] = st.inserted;
  j["blended"] = st.blended;
  j["deleted"] = learner.Memory().Deletions();
  j["outside"] = st.outside;
  if (!opt.generated.empty()) {
    j["generated"] = {{"samples", gen.samples},
                      {"median_distance_m", gen.score.median_m},
                      {"max_distance_m", gen.score.max_m},
                      {"speed_ratio", gen.score.speed_ratio}};
  }
  return j;
}

}  // namespace

void AddLearnCommand(CLI::App& app, LearnOptions& opt) {
  auto* cmd =
      app.add_subcommand("learn", "Stream a recorded trajectory (CSV t,x,y,z) through the learner");
  cmd->add_option("--input", opt.input, "CSV with a header containing t,x,y,z (s, m, robot frame)")
      ->required();
  cmd->add_option("--horizon", opt.horizon, "samples predicted after each sample")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--predictions", opt.predictions, "write step,t,h,x,y,z,matched rows here");
  cmd->add_option("--set", opt.sets, "NAME=VALUE, a learner parameter (repeatable)");
  cmd->add_option("--params", opt.params_file, "TOML file of NAME = VALUE parameters")
      ->check(CLI::ExistingFile);
  cmd->add_option("--rate", opt.rate, "learner rate, Hz (input is resampled to it)")
      ->check(FiniteRange(0.1, 1000.0))
      ->capture_default_str();
  cmd->add_option("--load-memory", opt.load_memory, "start from a saved learner state")
      ->check(CLI::ExistingFile);
  cmd->add_option("--save-memory", opt.save_memory, "save the learner state at the end");
  cmd->add_option("--recenter", opt.recenter,
                  "X Y Z: translate the input so that its mean position is here (m; for "
                  "recordings not in the robot frame)")
      ->expected(3);
  cmd->add_option("--time-scale", opt.time_scale,
                  "multiply the input's times before resampling (3 plays it three times slower)")
      ->check(FiniteRange(0.01, 100.0))
      ->capture_default_str();
  auto* gen = cmd->add_option("--generate", opt.generate,
                              "after the input, feed predictions back for SECONDS (Fig. 5)")
                  ->check(FiniteRange(0.0, 1e6));
  auto* gen_out = cmd->add_option("--generated", opt.generated, "write the generated t,x,y,z here");
  gen->needs(gen_out);
  gen_out->needs(gen);
  cmd->footer(ParamHelp());
}

int RunLearn(const LearnOptions& opt) {
  CheckLearnOutputs(opt);
  learning::Learner learner = LearnerFor(opt);
  const io::Trajectory input = InputOf(opt);
  std::cerr << "learn: " << input.size() << " samples at " << opt.rate << " Hz from " << opt.input
            << ", variant " << learner.Params().Get("variant") << "\n";
  LearnFiles files = OpenLearnFiles(opt);
  const learning::StreamOptions so = StreamOptionsFor(opt);
  const learning::StreamResult res = StreamInto(learner, input, opt, so, files.predictions.get());
  const Generated gen = GenerateInto(learner, input, opt, files.generated.get());
  if (files.memory) files.memory->Write(learner.Serialize());
  io::CommitAll({files.memory.get(), files.generated.get(), files.predictions.get()});
  std::cout << LearnSummary(learner, res, so, opt, gen).dump() << std::endl;
  return 0;
}

}  // namespace sticky::app

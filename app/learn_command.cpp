#include "sticky/app/learn_command.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "sticky/app/cli_common.h"
#include "sticky/io/outputs.h"
#include "sticky/io/trajectory.h"
#include "sticky/learning/evaluate.h"
#include "sticky/learning/learner.h"

namespace sticky::app {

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
  using learning::Learner;
  // the outputs, one transaction: checked before any work, renamed together at the end
  {
    io::OutputPlan plan;
    if (!opt.predictions.empty()) plan.Add(opt.predictions, "--predictions");
    if (!opt.generated.empty()) plan.Add(opt.generated, "--generated");
    if (!opt.save_memory.empty()) plan.Add(opt.save_memory, "--save-memory");
    CheckOutputs(plan);
  }
  // the learner: a saved one, or fresh, with the parameters given
  std::optional<Learner> learner;
  if (!opt.load_memory.empty()) {
    learner.emplace(learning::LearnerParams{});
    learner->Load(opt.load_memory);
    const auto params = AssembleParams(learner->Params(), opt.params_file, opt.sets);
    // a parameter the loaded memory refuses is told with the file it came from
    try {
      learner->SetParams(params);
    } catch (const core::ParamError& e) {
      throw core::ParamError(std::string(e.what()) + " (loaded from " + opt.load_memory + ")");
    }
  } else {
    learner.emplace(AssembleParams({}, opt.params_file, opt.sets));
  }

  io::Trajectory raw = io::ReadTrajectoryCsv(opt.input);
  for (double& t : raw.t) t *= opt.time_scale;
  if (opt.recenter.size() == 3) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : raw.p) mean += p;
    mean /= static_cast<double>(raw.p.size());
    const Eigen::Vector3d target(opt.recenter[0], opt.recenter[1], opt.recenter[2]);
    for (auto& p : raw.p) p += target - mean;
  }
  const io::Trajectory input = io::Resample(raw, opt.rate, opt.input);
  std::cerr << "learn: " << input.size() << " samples at " << opt.rate << " Hz from " << opt.input
            << ", variant " << learner->Params().Get("variant") << "\n";

  // every output is written under a temporary name, opened now (a bad path fails before any
  // work) and renamed into place only when all of them are complete
  auto open_output = [](const std::string& path) { return std::make_unique<io::AtomicFile>(path); };
  std::unique_ptr<io::AtomicFile> pred_file, gen_file, mem_file;
  if (!opt.predictions.empty()) {
    pred_file = open_output(opt.predictions);
    pred_file->Write("step,t,h,x,y,z,matched\n");
  }
  if (!opt.generated.empty()) gen_file = open_output(opt.generated);
  if (!opt.save_memory.empty()) mem_file = open_output(opt.save_memory);
  const double dt = 1.0 / opt.rate;
  const double t0 = input.t.front();
  learning::StreamOptions so;
  so.horizon = opt.horizon;
  std::erase_if(so.scored, [&](int h) { return h > opt.horizon; });
  so.time = true;
  std::string rows;
  if (pred_file) {
    so.on_prediction = [&](size_t step, int h, const learning::Prediction& p) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "%zu,%.6f,%d,%.9g,%.9g,%.9g,%d\n", step,
                    t0 + static_cast<double>(step + static_cast<size_t>(h)) * dt, h, p.p.x(),
                    p.p.y(), p.p.z(), p.matched ? 1 : 0);
      rows += buf;
      if (rows.size() > (1u << 20)) {
        pred_file->Write(rows);
        rows.clear();
      }
    };
  }
  const auto res = learning::Stream(*learner, input.p, so);
  if (pred_file) pred_file->Write(rows);

  size_t generated = 0;
  learning::GenerationScore gen_score;
  if (gen_file) {
    const auto count = static_cast<size_t>(std::llround(opt.generate * opt.rate));
    const auto gen = learning::Generate(*learner, count);
    generated = gen.size();
    gen_score = learning::ScoreGeneration(input.p, gen, gen.size() / 2);
    std::string text = "t,x,y,z\n";
    const double t_end = t0 + static_cast<double>(input.size() - 1) * dt;
    for (size_t k = 0; k < gen.size(); ++k) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "%.6f,%.9g,%.9g,%.9g\n",
                    t_end + static_cast<double>(k + 1) * dt, gen[k].x(), gen[k].y(), gen[k].z());
      text += buf;
    }
    gen_file->Write(text);
  }
  if (mem_file) mem_file->Write(learner->Serialize());
  io::CommitAll({mem_file.get(), gen_file.get(), pred_file.get()});

  nlohmann::ordered_json j;
  const auto& st = learner->Stats();
  j["samples"] = res.samples;
  j["prototypes"] = learner->Memory().Size();
  j["matched_fraction"] = res.MatchedFraction();
  j["us_per_sample"] = {{"median", learning::Quantile(res.sample_us, 0.5)},
                        {"p99", learning::Quantile(res.sample_us, 0.99)}};
  j["memory_bytes"] = learner->MemoryBytes();
  nlohmann::ordered_json err = nlohmann::ordered_json::object();
  for (int h : so.scored)
    if (res.error_count.count(h) && res.error_count.at(h) > 0)
      err[std::to_string(h)] = res.MeanError(h);
  j["error_m"] = err;
  j["variant"] = learner->Params().Get("variant");
  j["inserted"] = st.inserted;
  j["blended"] = st.blended;
  j["deleted"] = learner->Memory().Deletions();
  j["outside"] = st.outside;
  if (!opt.generated.empty()) {
    // the Fig. 5 experiment: how the second half of the generated path sits on the input
    j["generated"] = {{"samples", generated},
                      {"median_distance_m", gen_score.median_m},
                      {"max_distance_m", gen_score.max_m},
                      {"speed_ratio", gen_score.speed_ratio}};
  }
  std::cout << j.dump() << std::endl;
  return 0;
}

}  // namespace sticky::app

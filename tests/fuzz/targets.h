// The fuzz targets' bodies, one per input format, shared by the libFuzzer programs
// (fuzz_NAME.cpp) and the replay test that runs every corpus and regression file through
// them in the normal build (fuzz_replay_test.cpp).
//
// Each parses the bytes as its format would be read from a file. It returns normally when the
// input is accepted (and what came of it is finite and usable) or refused with the format's
// documented error; anything else (another exception, a NaN in the result) aborts, which is
// what libFuzzer reports as a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace sticky::fuzz {

void Csv(const uint8_t* data, size_t size);       // io::ParseTrajectoryCsv, then Resample
void Scenario(const uint8_t* data, size_t size);  // scenarios::ParseScenario
void Params(const uint8_t* data, size_t size);    // learning::ParseParams
void Memory(const uint8_t* data, size_t size);    // learning::Learner::Deserialize, then play on
void Urdf(const uint8_t* data, size_t size);      // robot::RobotModel::Parse

struct Target {
  const char* name;
  void (*run)(const uint8_t*, size_t);
};
/// The five, by the names of their corpus folders (tests/fuzz/corpus/NAME).
const std::vector<Target>& Targets();

}  // namespace sticky::fuzz

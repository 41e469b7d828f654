// One libFuzzer program per target: STICKY_FUZZ_TARGET names its body in targets.h.
#include <cstddef>
#include <cstdint>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  sticky::fuzz::STICKY_FUZZ_TARGET(data, size);
  return 0;
}

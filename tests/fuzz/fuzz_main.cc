// One libFuzzer target: TTLAB_FUZZ_TARGET names its entry in tests/fuzz/fuzz_entries.h.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return ttlab::fuzz::runFuzzTarget(TTLAB_FUZZ_TARGET, data, size);
}

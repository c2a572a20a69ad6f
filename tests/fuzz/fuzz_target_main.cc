// One libFuzzer target: nbv_fuzz_<NBV_FUZZ_TARGET> feeds each input to the loader of that
// name (fuzz_inputs.h). A broken property aborts with the reason, so libFuzzer saves the
// input as a crash; expected errors of the loader are not findings.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fuzz_inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const nbv::fuzz::Target target = nbv::fuzz::TargetNamed(NBV_FUZZ_TARGET);
  try {
    target(nbv::fuzz::Bytes(data, size));
  } catch (const nbv::fuzz::Finding& f) {
    std::fprintf(stderr, "==nbv_fuzz_%s finding: %s\n", NBV_FUZZ_TARGET, f.what());
    std::abort();
  }
  return 0;
}

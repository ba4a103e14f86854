#include "core/forecast/nn/nn_training.h"

#include <ATen/Parallel.h>
#include <dlfcn.h>

#include <climits>
#include <cstdlib>
#include <mutex>

#include "core/check.h"

namespace ttlab::nn {

void setTorchThreads(int threads) {
  TTLAB_CHECK(threads >= 1, "setTorchThreads", "threads = ", threads, ", expected >= 1");
  // The inter-op pool can be sized only before its first use, so only the first call sets it.
  static std::once_flag interop_once;
  std::call_once(interop_once, [threads] { at::set_num_interop_threads(threads); });
  at::set_num_threads(threads);
}

int torchThreads() { return at::get_num_threads(); }

std::string blasLibraryPath() {
  // Looked up at run time: LibTorch, not this library, links BLAS.
  void* sgemm = dlsym(RTLD_DEFAULT, "sgemm_");
  Dl_info info{};
  if (sgemm == nullptr || dladdr(sgemm, &info) == 0 || info.dli_fname == nullptr) return "";
  char resolved[PATH_MAX];
  if (realpath(info.dli_fname, resolved) == nullptr) return info.dli_fname;
  return resolved;
}

}  // namespace ttlab::nn

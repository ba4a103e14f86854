#include "experiments/lab/module_loader.h"

#include <dlfcn.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace ttlab::experiments {
namespace {

std::vector<std::string> candidatePaths(const std::string& file) {
  std::vector<std::string> paths;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) paths.push_back((exe.parent_path() / file).string());
  const std::string built = std::string(TTLAB_MODULE_DIR) + "/" + file;
  if (paths.empty() || paths.front() != built) paths.push_back(built);
  return paths;
}

const void* openModule(const std::string& name) {
  const std::string file = "lib" + name + ".so";
  std::string tried;
  for (const std::string& path : candidatePaths(file)) {
    // RTLD_NODELETE: the interface object and the code behind it live as long as the process.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (handle == nullptr) {
      tried += "\n  " + path + ": " + ::dlerror();
      continue;
    }
    const std::string symbol = "ttlab_module_" + name;
    auto* entry = reinterpret_cast<const void* (*)()>(::dlsym(handle, symbol.c_str()));
    if (entry == nullptr) throw std::runtime_error(path + ": no function " + symbol);
    return entry();
  }
  throw std::runtime_error("cannot load the module " + file + ":" + tried);
}

}  // namespace

const void* loadModule(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, const void*> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = loaded.find(name);
  if (it == loaded.end()) it = loaded.emplace(name, openModule(name)).first;
  return it->second;
}

}  // namespace ttlab::experiments

// Shared modules loaded on first use. The `ttlab` binary and the tests link neither LibTorch nor
// OSMesa nor OpenCV's video and image-file libraries: loading those costs about a second per
// process (relocations and static initialisers of ~280 shared libraries), which every command
// would pay, `ttlab --help` included. Their users reach them through small interfaces
// (nn_models.h, media.h) that the modules in experiments/lab/modules/ implement.
//
// A module "libNAME.so" is looked for beside the running executable (build/bin, or wherever the
// binary was installed with its modules), then in the build's bin folder. It exports one
// function, `extern "C" const void* ttlab_module_NAME()`, returning its interface object, which
// lives as long as the process (modules are never unloaded).
#pragma once

#include <string>

namespace ttlab::experiments {

// The interface object of module NAME; the first call loads it. Throws std::runtime_error naming
// the paths tried and the loader's reason if it cannot be loaded.
const void* loadModule(const std::string& name);

}  // namespace ttlab::experiments

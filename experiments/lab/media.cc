#include "experiments/lab/media.h"

#include "experiments/lab/module_loader.h"

namespace ttlab::experiments {

const Media& media() { return *static_cast<const Media*>(loadModule("ttlab_media_module")); }

}  // namespace ttlab::experiments

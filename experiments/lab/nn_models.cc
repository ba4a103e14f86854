#include "experiments/lab/nn_models.h"

#include "experiments/lab/module_loader.h"

namespace ttlab::experiments {

const NnModels& nnModels() { return *static_cast<const NnModels*>(loadModule("ttlab_nn_module")); }

}  // namespace ttlab::experiments

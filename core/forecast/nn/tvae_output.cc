// The TVAE's output names (core/forecast/nn/tvae.h), apart from tvae.cc so that reading a config
// needs no LibTorch.
#include <stdexcept>
#include <string>

#include "core/forecast/nn/tvae.h"

namespace ttlab::nn {

TvaeOutput parseTvaeOutput(const std::string& text) {
  if (text == "absolute") return TvaeOutput::kAbsolute;
  if (text == "residual") return TvaeOutput::kResidual;
  throw std::invalid_argument("TVAE output \"" + text + "\", expected absolute or residual");
}

const char* tvaeOutputName(TvaeOutput output) {
  return output == TvaeOutput::kResidual ? "residual" : "absolute";
}

}  // namespace ttlab::nn

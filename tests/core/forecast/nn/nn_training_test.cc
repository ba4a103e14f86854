// Tests for core/forecast/nn/nn_training.h.
#include "core/forecast/nn/nn_training.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ttlab::nn {
namespace {

TEST(NnTrainingTest, LibTorchUsesOpenBlas) {
  // LibTorch's BLAS resolves through Debian's libblas.so.3 alternative; reference BLAS made the
  // networks 5-17x slower here, so the OpenMP OpenBLAS build must be the one loaded.
  EXPECT_THAT(blasLibraryPath(), ::testing::HasSubstr("openblas"));
}

TEST(NnTrainingTest, ThreadsAreSetExplicitly) {
  setTorchThreads(1);
  EXPECT_EQ(torchThreads(), 1);
  try {
    setTorchThreads(0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "setTorchThreads: threads = 0, expected >= 1");
  }
}

}  // namespace
}  // namespace ttlab::nn

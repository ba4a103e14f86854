// Test fixture for MuJoCo tests: any MuJoCo warning fails the test (as in MuJoCo's own
// test/fixture.h). Warnings reach us through mju_user_warning and through mjData's counters.
#pragma once

#include <mujoco/mujoco.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ttlab::sim {

class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    warnings().clear();
    previous_ = mju_user_warning;
    mju_user_warning = [](const char* message) { warnings().push_back(message); };
  }
  void TearDown() override {
    mju_user_warning = previous_;
    for (const std::string& w : warnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
  }
  static std::vector<std::string>& warnings() {
    static std::vector<std::string> list;
    return list;
  }

 private:
  void (*previous_)(const char*) = nullptr;
};

}  // namespace ttlab::sim

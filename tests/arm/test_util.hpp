#pragma once
// Shared helpers of the arm tests.
#include <filesystem>
#include <string>

#include "../common/test_support.hpp"
#include "jig/arm/config.hpp"
#include "jig/arm/sim.hpp"
#include "jig/core/file_io.hpp"

namespace jig::arm::test {

inline std::filesystem::path arm_json() { return std::filesystem::path(JIG_DATASETS) / "arm" / "arm.json"; }
inline std::filesystem::path fixture_plan() { return std::filesystem::path(JIG_DATASETS) / "arm" / "plan-two-moves.json"; }
inline std::filesystem::path tmp(const std::string& name) {
  const auto dir = std::filesystem::path(JIG_TEST_TMP) / "arm_tmp";
  std::filesystem::create_directories(dir);
  return dir / name;
}
inline ArmConfig default_arm() { return read_arm_config(arm_json()); }
// The default arm with fast bus settings for in-process tests.
inline ArmConfig fast_arm() {
  ArmConfig a = default_arm();
  a.bus.timeout_ms = 2;
  a.bus.poll_interval_ms = 1;
  return a;
}
// A simulator that drops and corrupts replies at these rates [probability], seeded.
inline SimOptions faulty_sim(double drop, double corrupt, std::uint64_t seed) {
  SimOptions o;
  o.drop = drop;
  o.corrupt = corrupt;
  o.seed = seed;
  return o;
}

}  // namespace jig::arm::test

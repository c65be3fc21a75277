#pragma once
// The arm description `arm.json` (format "jig-arm/1"): joints, links, gripper,
// table height, base pose, motion and bus settings. Angles in the file are in
// degrees, lengths in mm; in memory angles are radians.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "jig/core/types.hpp"

namespace jig::arm {

constexpr int kArmJoints = 4;  // pan, shoulder, elbow, wrist pitch (+ gripper)

// Bounds of an arm file's values (read_arm_config throws InputError beyond them).
inline constexpr double kMaxArmCoordinateMm = 10000;  // [mm] base position, heights (a table of 10 m)
inline constexpr double kMaxLinkMm = 2000;            // [mm] link lengths, openings, motion distances
inline constexpr double kMinSlideStepMm = 0.1;        // [mm] motion.slide_step (steps per slide stay bounded)
inline constexpr double kMaxJointAngleDeg = 360;      // [deg] joint limits and home angles
inline constexpr double kMaxServoSpeedDps = 1000;     // [deg/s] configured max speeds (the AX-12A caps them: 354 at no load, 12 V)
inline constexpr double kMinSupplyVoltage = 5.0;      // [V] bus.supply_voltage (the voltage limit registers' range, 50..250 x 0.1 V)
inline constexpr double kMaxSupplyVoltage = 25.0;     // [V]
inline constexpr double kMaxBusTimeMs = 600000;       // [ms] bus timeouts and intervals
inline constexpr double kMaxSlideSteps = 100000;      // slide steps of one move (plan_trajectory refuses more)

struct JointConfig {
  std::string name;
  std::uint8_t id = 0;
  double zero_offset_deg = 150.0;  // servo angle (0..300 deg) at joint angle 0
  int direction = 1;               // +1 or -1: servo angle = zero + direction * joint angle
  double min_rad = 0, max_rad = 0; // joint limits
  double max_speed_rad_s = 1.0;   // as configured; the servo's cap at the supply voltage may be lower
  // Servo position [0..1023] of a joint angle [rad] (rounded).
  int to_position(double q_rad) const;
  double from_position(int position) const;  // [rad]
};

struct GripperConfig {
  std::uint8_t id = 0;
  std::vector<std::pair<double, int>> map;  // (opening between the fingers [mm], servo position), ascending mm
  double min_opening = 0, max_opening = 0;  // [mm]
  double max_speed_rad_s = 1.0;
  int to_position(double opening_mm) const;  // linear in the map; precondition: within [min, max]
};

struct Links {
  double base = 41.5;      // mounting plane to shoulder axis [mm]
  double upper_arm = 106;  // shoulder to elbow
  double forearm = 106;    // elbow to wrist
  double hand = 112;       // wrist axis to the grasp point between the fingertips
};

struct MotionConfig {
  double safe_height = 40;     // grasp-point height for carrying [mm above the table]
  double grasp_height = 6;     // grasp-point height when holding an object
  double slide_step = 2;       // longest straight-line step of a slide [mm]
  double squeeze = 1;          // close this much below the grasp width [mm]
  double open_margin = 10;     // open this much above the grasp width [mm]
  double yaw_tolerance = 0.1;  // [rad] allowed gripper yaw error (no wrist roll on a 4-DOF arm)
  int arrive_tolerance = 3;    // [position units]
  std::array<double, kArmJoints> home{};  // [rad]
  double home_opening = 30;    // [mm]
};

enum class StopMode { torque_off, hold };

struct BusConfig {
  unsigned baud = 1000000;
  double timeout_ms = 20;
  int retries = 3;
  double poll_interval_ms = 5;
  double step_timeout_factor = 3;  // a step may take this times its nominal duration...
  double step_timeout_margin_s = 1;// ...plus this
  StopMode on_stop = StopMode::torque_off;
  double supply_voltage = 12;      // servo supply [V]: caps the joints' speeds at the AX-12A's no-load speed there
};

struct ArmConfig {
  std::string name;
  std::string source;  // file it came from (messages)
  std::array<JointConfig, kArmJoints> joints;
  GripperConfig gripper;
  Links links;
  double table_height = 0;  // table surface above the arm's mounting plane [mm]
  Pose2d X_WB;              // pose of the arm base in the table frame (x axis = pan 0)
  MotionConfig motion;
  BusConfig bus;
  std::vector<std::uint8_t> servo_ids() const;  // joints then gripper
  // This arm with every joint's and the gripper's max speed times `factor`
  // (precondition: 0 < factor <= 1; `exec --speed`, `arm home`).
  ArmConfig slowed(double factor) const;
};

// Parses arm.json; throws InputError naming the file, field and bad value.
ArmConfig parse_arm_config(const std::string& text, const std::string& source,
                           std::vector<std::string>* warnings = nullptr);
ArmConfig read_arm_config(const std::filesystem::path& path, std::vector<std::string>* warnings = nullptr);
// data_dir()/arm/arm.json (PhantomX Pincher-class arm): PREFIX/share/jig when installed, else datasets/.
std::filesystem::path default_arm_config_path();

}  // namespace jig::arm

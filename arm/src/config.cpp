#include "jig/arm/config.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "jig/arm/control_table.hpp"
#include "jig/core/assert.hpp"
#include "jig/core/data_dir.hpp"
#include "jig/core/error.hpp"
#include "jig/core/file_io.hpp"
#include "jig/core/json_fields.hpp"


namespace jig::arm {

namespace {
using json::Field;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::array<const char*, kArmJoints> kJointNames{"pan", "shoulder", "elbow", "wrist"};

std::uint8_t servo_id(const Field& f) {
  const double v = f.number();
  if (v != std::floor(v) || v < 0 || v > 253) f.fail(fmt::format("expected a servo id 0..253, got {}", json::brief(f.value())));
  return static_cast<std::uint8_t>(v);
}

int integer(const Field& f, int lo, int hi) {
  const double v = f.number();
  if (v != std::floor(v) || v < lo || v > hi)
    f.fail(fmt::format("expected an integer in {}..{}, got {}", lo, hi, json::brief(f.value())));
  return static_cast<int>(v);
}

// A number in [lo, hi] (`unit` for the message), else the field's InputError.
double bounded(const Field& f, double lo, double hi, const char* unit) {
  const double v = f.number();
  if (!(v >= lo && v <= hi)) f.fail(fmt::format("expected a number in [{:g}, {:g}] {}, got {}", lo, hi, unit, json::brief(f.value())));
  return v;
}
// A number in (0, hi].
double positive_bounded(const Field& f, double hi, const char* unit) {
  const double v = f.positive_number();
  if (!(v <= hi)) f.fail(fmt::format("expected a number in (0, {:g}] {}, got {}", hi, unit, json::brief(f.value())));
  return v;
}

double opt(const Field& parent, const std::string& key, double def) {
  return parent.has(key) ? bounded(parent[key], -kMaxArmCoordinateMm, kMaxArmCoordinateMm, "mm") : def;
}
}  // namespace

int JointConfig::to_position(double q_rad) const {
  return static_cast<int>(std::lround((zero_offset_deg + direction * q_rad / kDeg) / kDegPerUnit));
}
double JointConfig::from_position(int position) const {
  return (position * kDegPerUnit - zero_offset_deg) * direction * kDeg;
}

int GripperConfig::to_position(double opening_mm) const {
  std::size_t i = 1;
  while (i + 1 < map.size() && opening_mm > map[i].first) ++i;
  const auto [x0, p0] = map[i - 1];
  const auto [x1, p1] = map[i];
  const double t = (opening_mm - x0) / (x1 - x0);
  return static_cast<int>(std::lround(p0 + t * (p1 - p0)));
}

ArmConfig ArmConfig::slowed(double factor) const {
  JIG_ASSERT(factor > 0 && factor <= 1, "ArmConfig::slowed: factor outside (0, 1]");
  ArmConfig out = *this;
  for (auto& j : out.joints) j.max_speed_rad_s *= factor;
  out.gripper.max_speed_rad_s *= factor;
  return out;
}

std::vector<std::uint8_t> ArmConfig::servo_ids() const {
  std::vector<std::uint8_t> ids;
  for (const auto& j : joints) ids.push_back(j.id);
  ids.push_back(gripper.id);
  return ids;
}

ArmConfig parse_arm_config(const std::string& text, const std::string& source, std::vector<std::string>* warnings) {
  const json::Json doc = json::parse(text, source);
  const Field root(doc, source);
  root.require_object();
  const std::string format = root["format"].string();
  if (format != "jig-arm/1") root["format"].fail(fmt::format("expected \"jig-arm/1\", got \"{}\"", format));
  ArmConfig c;
  c.source = source;
  c.name = root.has("name") ? root["name"].string() : "arm";

  const Field joints = root["joints"];
  if (joints.array_size() != kArmJoints)
    joints.fail(fmt::format("expected {} joints (pan, shoulder, elbow, wrist), got {}", kArmJoints, joints.array_size()));
  for (std::size_t i = 0; i < kArmJoints; ++i) {
    const Field f = joints[i];
    JointConfig& j = c.joints[i];
    j.name = f["name"].string();
    if (j.name != kJointNames[i])
      f["name"].fail(fmt::format("expected joint {} to be \"{}\", got \"{}\"", i, kJointNames[i], j.name));
    j.id = servo_id(f["id"]);
    j.zero_offset_deg = f["zero_offset_deg"].number();
    if (j.zero_offset_deg < 0 || j.zero_offset_deg > 300)
      f["zero_offset_deg"].fail(fmt::format("expected a servo angle in 0..300 deg, got {}", j.zero_offset_deg));
    j.direction = integer(f["direction"], -1, 1);
    if (j.direction == 0) f["direction"].fail("expected 1 or -1, got 0");
    const double lo = bounded(f["min_deg"], -kMaxJointAngleDeg, kMaxJointAngleDeg, "deg"),
                 hi = bounded(f["max_deg"], -kMaxJointAngleDeg, kMaxJointAngleDeg, "deg");
    if (!(lo < hi)) f["max_deg"].fail(fmt::format("expected max_deg > min_deg ({}), got {}", lo, hi));
    j.min_rad = lo * kDeg;
    j.max_rad = hi * kDeg;
    for (const auto& [key, q] : {std::pair{"min_deg", j.min_rad}, std::pair{"max_deg", j.max_rad}}) {
      // to_position's value, clamped before rounding: lround of a huge angle
      // (1e300 deg) is unspecified and could land inside 0..1023.
      const double units = (j.zero_offset_deg + j.direction * q / kDeg) / kDegPerUnit;
      const long long pos = std::llround(std::clamp(units, -1e9, 1e9));
      if (pos < 0 || pos > 1023)
        f[key].fail(fmt::format("{} deg maps to servo position {}, outside 0..1023 (zero_offset_deg {}, direction {})",
                                q / kDeg, pos, j.zero_offset_deg, j.direction));
    }
    j.max_speed_rad_s = positive_bounded(f["max_speed_dps"], kMaxServoSpeedDps, "deg/s") * kDeg;
    if (warnings) f.warn_unknown({"name", "id", "zero_offset_deg", "direction", "min_deg", "max_deg", "max_speed_dps"}, *warnings);
  }

  const Field g = root["gripper"];
  c.gripper.id = servo_id(g["id"]);
  const Field map = g["map"];
  if (map.array_size() < 2) map.fail("expected at least 2 [opening_mm, position] pairs");
  for (std::size_t i = 0; i < map.array_size(); ++i) {
    const Field pair = map[i];
    if (pair.array_size() != 2) pair.fail(fmt::format("expected [opening_mm, position], got {}", json::brief(pair.value())));
    const double mm = bounded(pair[std::size_t{0}], 0, kMaxLinkMm, "mm");
    const int pos = integer(pair[std::size_t{1}], 0, 1023);
    if (!c.gripper.map.empty() && !(mm > c.gripper.map.back().first))
      pair.fail(fmt::format("openings must increase, got {} after {}", mm, c.gripper.map.back().first));
    c.gripper.map.emplace_back(mm, pos);
  }
  c.gripper.min_opening = bounded(g["min_opening"], 0, kMaxLinkMm, "mm");
  c.gripper.max_opening = positive_bounded(g["max_opening"], kMaxLinkMm, "mm");
  if (!(c.gripper.min_opening < c.gripper.max_opening))
    g["max_opening"].fail(fmt::format("expected max_opening > min_opening ({}), got {}", c.gripper.min_opening,
                                      c.gripper.max_opening));
  if (c.gripper.min_opening < c.gripper.map.front().first || c.gripper.max_opening > c.gripper.map.back().first)
    g["map"].fail(fmt::format("must cover the openings {}..{} mm, covers {}..{}", c.gripper.min_opening,
                              c.gripper.max_opening, c.gripper.map.front().first, c.gripper.map.back().first));
  c.gripper.max_speed_rad_s = positive_bounded(g["max_speed_dps"], kMaxServoSpeedDps, "deg/s") * kDeg;
  if (warnings) g.warn_unknown({"id", "map", "min_opening", "max_opening", "max_speed_dps"}, *warnings);

  const Field links = root["links"];
  c.links = {bounded(links["base"], 0, kMaxLinkMm, "mm"), positive_bounded(links["upper_arm"], kMaxLinkMm, "mm"),
             positive_bounded(links["forearm"], kMaxLinkMm, "mm"), positive_bounded(links["hand"], kMaxLinkMm, "mm")};
  if (warnings) links.warn_unknown({"base", "upper_arm", "forearm", "hand"}, *warnings);
  c.table_height = bounded(root["table_height"], -kMaxArmCoordinateMm, kMaxArmCoordinateMm, "mm");
  c.X_WB = root["base_pose"].pose();
  if (!(std::abs(c.X_WB.tx) <= kMaxArmCoordinateMm && std::abs(c.X_WB.ty) <= kMaxArmCoordinateMm &&
        std::abs(c.X_WB.theta) <= 4 * std::numbers::pi))
    root["base_pose"].fail(fmt::format("expected [x, y] within +-{:g} mm and theta within +-4 pi rad, got {}",
                                       kMaxArmCoordinateMm, json::brief(root["base_pose"].value())));

  if (root.has("motion")) {
    const Field m = root["motion"];
    m.require_object();
    MotionConfig& mc = c.motion;
    mc.safe_height = opt(m, "safe_height", mc.safe_height);
    mc.grasp_height = opt(m, "grasp_height", mc.grasp_height);
    if (m.has("slide_step")) mc.slide_step = bounded(m["slide_step"], kMinSlideStepMm, kMaxLinkMm, "mm");
    if (m.has("squeeze")) mc.squeeze = bounded(m["squeeze"], 0, kMaxLinkMm, "mm");
    if (m.has("open_margin")) mc.open_margin = bounded(m["open_margin"], 0, kMaxLinkMm, "mm");
    if (m.has("yaw_tolerance_deg")) mc.yaw_tolerance = bounded(m["yaw_tolerance_deg"], 0, 180, "deg") * kDeg;
    if (m.has("arrive_tolerance")) mc.arrive_tolerance = integer(m["arrive_tolerance"], 0, 100);
    if (m.has("home_deg")) {
      const Field h = m["home_deg"];
      if (h.array_size() != kArmJoints) h.fail(fmt::format("expected {} joint angles", kArmJoints));
      for (std::size_t i = 0; i < kArmJoints; ++i) {
        const double q = bounded(h[i], -kMaxJointAngleDeg, kMaxJointAngleDeg, "deg") * kDeg;
        if (q < c.joints[i].min_rad || q > c.joints[i].max_rad)
          h[i].fail(fmt::format("{} deg is outside the {} limits", q / kDeg, c.joints[i].name));
        mc.home[i] = q;
      }
    }
    if (m.has("home_opening")) mc.home_opening = bounded(m["home_opening"], 0, kMaxLinkMm, "mm");
    if (mc.home_opening < c.gripper.min_opening || mc.home_opening > c.gripper.max_opening)
      m["home_opening"].fail(fmt::format("{} mm is outside the gripper's {}..{} mm", mc.home_opening,
                                         c.gripper.min_opening, c.gripper.max_opening));
    if (!(mc.safe_height > mc.grasp_height))
      m["safe_height"].fail(fmt::format("expected safe_height > grasp_height ({}), got {}", mc.grasp_height, mc.safe_height));
    if (warnings)
      m.warn_unknown({"safe_height", "grasp_height", "slide_step", "squeeze", "open_margin", "yaw_tolerance_deg",
                      "arrive_tolerance", "home_deg", "home_opening"},
                     *warnings);
  }
  if (root.has("bus")) {
    const Field b = root["bus"];
    b.require_object();
    BusConfig& bc = c.bus;
    if (b.has("baud")) bc.baud = static_cast<unsigned>(integer(b["baud"], 1200, 4500000));
    if (b.has("timeout_ms")) bc.timeout_ms = positive_bounded(b["timeout_ms"], kMaxBusTimeMs, "ms");
    if (b.has("retries")) bc.retries = integer(b["retries"], 0, 20);
    if (b.has("poll_interval_ms")) bc.poll_interval_ms = bounded(b["poll_interval_ms"], 0, kMaxBusTimeMs, "ms");
    if (b.has("step_timeout_factor")) bc.step_timeout_factor = positive_bounded(b["step_timeout_factor"], 1000, "");
    if (b.has("step_timeout_margin_s"))
      bc.step_timeout_margin_s = bounded(b["step_timeout_margin_s"], 0, kMaxBusTimeMs / 1000, "s");
    if (b.has("supply_voltage")) bc.supply_voltage = bounded(b["supply_voltage"], kMinSupplyVoltage, kMaxSupplyVoltage, "V");
    if (b.has("on_stop")) {
      const std::string s = b["on_stop"].string();
      if (s == "torque_off") bc.on_stop = StopMode::torque_off;
      else if (s == "hold") bc.on_stop = StopMode::hold;
      else b["on_stop"].fail(fmt::format("expected \"torque_off\" or \"hold\", got \"{}\"", s));
    }
    if (warnings)
      b.warn_unknown({"baud", "timeout_ms", "retries", "poll_interval_ms", "step_timeout_factor",
                      "step_timeout_margin_s", "on_stop", "supply_voltage"},
                     *warnings);
  }
  auto ids = c.servo_ids();
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
    root["joints"].fail("two servos (joints or gripper) share an id");
  if (warnings)
    root.warn_unknown({"format", "name", "joints", "gripper", "links", "table_height", "base_pose", "motion", "bus"},
                      *warnings);
  return c;
}

ArmConfig read_arm_config(const std::filesystem::path& path, std::vector<std::string>* warnings) {
  return parse_arm_config(read_file(path), path.string(), warnings);
}

std::filesystem::path default_arm_config_path() { return data_dir() / "arm" / "arm.json"; }

}  // namespace jig::arm

#include "ssg/sim/closure_tracking.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "ssg/arm/inverse_kinematics.h"
#include "ssg/arm/robot_model.h"
#include "ssg/gripper/motor_backend.h"

namespace ssg::sim {

namespace {

// The state machine's MotorBackend on the world's servos; every physics step of an
// Update is reported to `after_step`, so the tracks see the motion at 1 ms.
class WorldServoBackend : public gripper::MotorBackend {
 public:
  WorldServoBackend(World& world, std::function<void()> after_step)
      : world_(world), after_step_(std::move(after_step)) {}

  void SetGoalPosition(gripper::Motor motor, double position_rad) override {
    Slot(motor).goal_rad = position_rad;
    Apply(motor);
  }
  void SetTorqueLimit(gripper::Motor motor, double torque_nm) override {
    Slot(motor).limit_nm = torque_nm;
    Apply(motor);
  }
  double PresentPosition(gripper::Motor motor) const override {
    return world_.Servo(motor).position_rad;
  }
  double PresentLoad(gripper::Motor motor) const override { return world_.Servo(motor).load_nm; }
  void Update(double dt_s) override {
    const int steps =
        std::max(1, static_cast<int>(std::lround(dt_s / world_.spec().physics.timestep_s)));
    for (int k = 0; k < steps; ++k) {
      world_.Step();
      after_step_();
    }
  }

 private:
  struct Command {
    double goal_rad = 0.0;
    double limit_nm = 0.0;
  };
  Command& Slot(gripper::Motor motor) { return commands_[static_cast<int>(motor)]; }
  void Apply(gripper::Motor motor) {
    world_.SetServoGoal(motor, Slot(motor).goal_rad, Slot(motor).limit_nm);
  }

  World& world_;
  std::function<void()> after_step_;
  Command commands_[2];
};

void CheckOptions(const ClosureTrackingOptions& o, double timestep_s) {
  auto bad = [](const std::string& what) { throw SimError("closure tracking: " + what); };
  if (o.samples < 2) bad("samples = " + std::to_string(o.samples) + " must be >= 2");
  auto positive = [&](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0) {
      std::ostringstream os;
      os << name << " = " << v << " must be a finite number > 0";
      bad(os.str());
    }
  };
  positive(o.control_period_s, "control_period_s [s]");
  positive(o.settle_window_s, "settle_window_s [s]");
  positive(o.settle_tolerance_m, "settle_tolerance_m [m]");
  positive(o.timeout_s, "timeout_s [s]");
  if (!std::isfinite(o.open_settle_s) || o.open_settle_s < 0)
    bad("open_settle_s [s] must be a finite number >= 0");
  if (o.control_period_s < timestep_s || o.settle_window_s < timestep_s) {
    std::ostringstream os;
    os << "control_period_s and settle_window_s must be at least the physics time step ("
       << timestep_s << " s)";
    bad(os.str());
  }
}

// The point of a track sampled every `dt_s` at time t (linear between samples).
Eigen::Vector3d At(const std::vector<Eigen::Vector3d>& track, double dt_s, double t_s) {
  const double u = std::clamp(t_s / dt_s, 0.0, static_cast<double>(track.size() - 1));
  const size_t i = std::min(static_cast<size_t>(u), track.size() - 1);
  if (i + 1 >= track.size()) return track.back();
  const double a = u - static_cast<double>(i);
  return (1.0 - a) * track[i] + a * track[i + 1];
}

}  // namespace

Eigen::Isometry3d FreeSpaceHandPose(const Eigen::Vector3d& p_base_m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = -Eigen::Vector3d::UnitY();  // x = y × z
  X.linear().col(1) = Eigen::Vector3d::UnitX();
  X.linear().col(2) = Eigen::Vector3d::UnitZ();
  X.translation() = p_base_m;
  return X;
}

WorldSpec FreeSpaceWorldSpec(const hand::HandGeometry& hand, const Eigen::Isometry3d& X_base_hand) {
  WorldSpec spec;
  spec.hand = hand;
  const arm::RobotModel robot = arm::RobotModel::LoadDefault();
  const arm::InverseKinematics ik(robot, robot.X_7_hand());
  const arm::IkOptions ik_options;
  const arm::IkResult r = ik.Solve(X_base_hand, {ik_options.preferred}, ik_options);
  if (!r.success) {
    std::ostringstream os;
    os << "FreeSpaceWorldSpec: the arm cannot hold {H} at ["
       << X_base_hand.translation().transpose()
       << "] m in that orientation (no inverse-kinematics solution); choose a pose within reach";
    throw SimError(os.str());
  }
  spec.q_initial_rad = r.q;
  return spec;
}

namespace {

// The tracks of the reference points, one sample per physics step since the close
// command.
using RawTracks = std::vector<std::vector<Eigen::Vector3d>>;

// [rad/s] a servo slower than this has stopped (the shaft's no-load speed is 11.9).
constexpr double kStoppedRadps = 0.05;

// Whether the drive has finished: both servos stopped and, with the state machine, the
// gripper holding or closed on nothing.
bool DriveFinished(const ClosureTrackingOptions& options, const World& world,
                   const gripper::GripperStateMachine& machine) {
  bool done = std::abs(world.Servo(gripper::Motor::kFinger).velocity_radps) < kStoppedRadps &&
              std::abs(world.Servo(gripper::Motor::kScoop).velocity_radps) < kStoppedRadps;
  if (options.drive == ClosingDrive::kStateMachine) {
    done = done &&
           (machine.state() == gripper::GripperState::kReadyToBeExtended ||
            (machine.state() == gripper::GripperState::kFlexing && machine.fingers_closed_empty()));
  }
  return done;
}

// Whether every track moved less than the tolerance over the `window` steps up to n.
bool TracksStill(const RawTracks& raw, int n, int window, double tolerance_m) {
  bool still = true;
  for (const auto& track : raw) {
    if ((track[n] - track[n - window]).norm() > tolerance_m) still = false;
  }
  return still;
}

[[noreturn]] void ThrowNotSettled(const ClosureTrackingOptions& options,
                                  const hand::FingerSetting& setting, const World& world,
                                  const gripper::GripperStateMachine& machine) {
  std::ostringstream os;
  os << "closure tracking: the hand did not settle within " << options.timeout_s
     << " s of closing (theta_L " << setting.theta_left_rad << ", theta_R "
     << setting.theta_right_rad << " rad; gripper state " << gripper::ToString(machine.state())
     << ", finger servo at " << world.Servo(gripper::Motor::kFinger).position_rad << " rad, load "
     << world.Servo(gripper::Motor::kFinger).load_nm
     << " N*m); raise timeout_s or settle_tolerance_m";
  throw SimError(os.str());
}

// Closes the hand with the drive of `options` until it has settled; returns the step of
// the closed sample. `contact`: whether the state machine took a stall for a contact.
int CloseUntilSettled(const ClosureTrackingOptions& options, const hand::FingerSetting& setting,
                      const RawTracks& raw, World* world, WorldServoBackend* backend,
                      gripper::GripperStateMachine* machine, bool* contact) {
  const double dt_s = world->spec().physics.timestep_s;
  const int window = std::max(1, static_cast<int>(std::lround(options.settle_window_s / dt_s)));
  const int max_steps = static_cast<int>(std::lround(options.timeout_s / dt_s));
  int done_step = -1;  // first step at which the drive had finished
  int end_step = -1;   // the closed sample
  while (end_step < 0) {
    if (options.drive == ClosingDrive::kStateMachine) {
      machine->Step(options.control_period_s);
      *contact = *contact || machine->state() == gripper::GripperState::kContact ||
                 machine->state() == gripper::GripperState::kReadyToBeExtended;
    } else {
      backend->Update(options.control_period_s);
    }
    const int n = static_cast<int>(raw[0].size()) - 1;  // steps since the close command
    const bool done = DriveFinished(options, *world, *machine);
    if (done && done_step < 0) done_step = n;
    if (!done) done_step = -1;
    // The hand was already at rest at the start of the window: that is the closed pose.
    if (done_step >= 0 && n >= window && TracksStill(raw, n, window, options.settle_tolerance_m))
      end_step = std::max(done_step, n - window);
    if (end_step < 0 && n >= max_steps) ThrowNotSettled(options, setting, *world, *machine);
  }
  return end_step;
}

// The closure up to the closed sample `end_step`, the tracks resampled to
// options.samples from open to closed.
SimulatedClosure ClosureOf(const ClosureTrackingOptions& options,
                           const std::vector<hand::ReferencePoint>& points, const RawTracks& raw,
                           int end_step, bool contact, const World& world,
                           const gripper::GripperStateMachine& machine) {
  const double dt_s = world.spec().physics.timestep_s;
  SimulatedClosure out;
  out.settle_time_s = end_step * dt_s;
  out.final_state = options.drive == ClosingDrive::kStateMachine ? machine.state()
                                                                 : gripper::GripperState::kFlexing;
  out.contact_detected = contact;
  out.finger = world.Servo(gripper::Motor::kFinger);
  out.scoop = world.Servo(gripper::Motor::kScoop);
  out.tracks.points_m.resize(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    out.tracks.names.push_back(hand::ReferencePointName(points[k]));
    for (int j = 0; j < options.samples; ++j) {
      const double t = out.settle_time_s * j / (options.samples - 1);
      out.tracks.points_m[k].push_back(At(raw[k], dt_s, t));
    }
  }
  return out;
}

}  // namespace

SimulatedClosure TrackSimulatedClosure(const WorldSpec& spec, const hand::FingerSetting& setting,
                                       const std::vector<hand::ReferencePoint>& points,
                                       const ClosureTrackingOptions& options) {
  CheckOptions(options, spec.physics.timestep_s);
  if (points.empty()) throw SimError("closure tracking: no reference points to track");

  World world(spec);
  // Step 1 of section 3.2: the configuration set on the open hand, as by hand on the real
  // gripper, and left to settle under gravity before the closing starts.
  world.SetFingerSetting(setting);
  const double dt_s = spec.physics.timestep_s;
  world.Step(static_cast<int>(std::lround(options.open_settle_s / dt_s)));

  // Steps 2-3: the reference points tracked at every physics step.
  RawTracks raw(points.size());
  auto record = [&] {
    for (size_t k = 0; k < points.size(); ++k)
      raw[k].push_back(world.ReferencePointInHand(points[k]));
  };
  record();

  WorldServoBackend backend(world, record);
  gripper::GripperStateMachine machine(options.gripper, backend);
  if (options.drive == ClosingDrive::kStateMachine) {
    machine.Command(gripper::GripperCommand::kClose);
  } else {
    world.SetServoGoal(gripper::Motor::kFinger, options.gripper.finger_closed_rad,
                       options.gripper.flexing_torque_limit_nm);
  }
  bool contact = false;
  const int end_step =
      CloseUntilSettled(options, setting, raw, &world, &backend, &machine, &contact);
  return ClosureOf(options, points, raw, end_step, contact, world, machine);
}

SimulatedClosureSignature SimulateClosureSignature(const WorldSpec& spec,
                                                   const hand::NamedConfiguration& configuration,
                                                   const ClosureTrackingOptions& options,
                                                   hand::DirectionRule rule) {
  SimulatedClosureSignature out;
  out.configuration = configuration;
  out.closure =
      TrackSimulatedClosure(spec, configuration.setting, configuration.reference_points, options);
  out.signature = hand::ComputeClosureSignature(out.closure.tracks, rule);
  return out;
}

}  // namespace ssg::sim

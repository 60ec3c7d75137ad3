#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "ssg/framework/component.h"
#include "ssg/msgs/types.h"

namespace ssg::util {

/// Evaluation of one simulated trial from outside the pipeline: the task's `outcome`,
/// every `task_status` detail, and the simulator's ground truth (`object_states`) at
/// the simulated time of the outcome. Writes one JSON line when the outcome arrives
/// (or, without one, when the process stops), then stops its process. For tests and
/// experiments that run a deployment with `ssg run` and need a verdict that does not
/// depend on log lines. Ports and parameters: README.md.
class TrialRecorder final : public Component {
 public:
  static constexpr PluginKind kKind = PluginKind::kUtility;
  static constexpr const char* kDescription =
      "records a trial: the task's outcome and statuses, the ground-truth object poses at the "
      "outcome; one JSON line";

  /// Every parameter of the component (README.md is generated from it).
  struct Params {
    double joint_speed_period_s = 0.0;
    std::string object;
    std::string out_file;
    bool stop_on_outcome = true;

    template <typename Archive>
    void Describe(Archive* a);
  };

  TrialRecorder();
  void OnConfigure() override;
  void OnDeactivate() override;

 private:
  struct Pose {
    std::string name;
    double position_m[3];
    double orientation_xyzw[4];
    bool touches_scoop, touches_fingers, touches_table;
  };
  struct States {
    int64_t stamp_ns;
    std::vector<Pose> objects;
  };
  void OnOutcome(const msgs::TaskOutcome& m);
  void OnObjectStates(const msgs::ObjectStates& m);
  void OnStatus(const msgs::TaskStatus& m);
  void OnControllerStatus(const msgs::ControllerStatus& m);
  void OnJointState(const msgs::JointState& m);
  /// The arrays the line ends with: "statuses", and the arm's if recorded.
  std::string Tail() const;
  void Write(const std::string& json);

  InputBase* outcome_in_ = nullptr;
  Params p_;
  bool written_ = false;
  // The last ground-truth samples: the outcome's stamp picks one of them.
  std::deque<States> states_;
  std::vector<std::string> statuses_;
  // The controller's phase changes, "<stamp [s]>|<PHASE>|<detail>".
  std::vector<std::string> controller_phases_;
  int last_phase_ = -1;
  // The arm's fastest joint, [stamp s, max |qd| rad/s], every joint_speed_period_s.
  int64_t next_speed_ns_ = 0;
  std::vector<std::pair<double, double>> joint_speeds_;
};

}  // namespace ssg::util

#include "quadruped_dynamixel/servo_model.h"

#include <algorithm>
#include <cmath>

namespace quadruped_dynamixel
{
FirstOrderServoModel::FirstOrderServoModel(const Options& o) : o_(o)
{
}

void FirstOrderServoModel::reset(std::vector<ServoOutput>& out)
{
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = ServoOutput{i < o_.initial.size() ? o_.initial[i] : 0.0, 0.0, 0.0};
}

void FirstOrderServoModel::step(double dt, const std::vector<ServoInput>& in, std::vector<ServoOutput>& out)
{
  for (std::size_t i = 0; i < in.size() && i < out.size(); ++i)
  {
    ServoOutput& s = out[i];
    if (!in[i].torque_enabled)
    {
      s.velocity = 0.0;
      s.current = 0.0;
      continue;
    }
    const double err = in[i].goal - s.position;
    double vmax = o_.max_speed;
    if (in[i].profile_velocity > 0.0)
      vmax = std::min(vmax, in[i].profile_velocity);
    double v = std::clamp(o_.gain * err, -vmax, vmax);
    // Do not overshoot within one step.
    if (std::abs(v * dt) > std::abs(err))
      v = err / dt;
    s.position += v * dt;
    s.velocity = v;
    s.current = std::clamp(o_.current_per_rad * (in[i].goal - s.position), -o_.stall_current, o_.stall_current);
  }
}
}  // namespace quadruped_dynamixel

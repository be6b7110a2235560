// Nodelet of the attitude filter: same AttitudeRos class as attitude_node.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "quadruped_attitude/attitude_ros.h"

namespace quadruped_attitude
{
class AttitudeNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    // Single-threaded handles: the filter sees samples in order.
    node_ = std::make_unique<AttitudeRos>(getNodeHandle(), getPrivateNodeHandle());
  }

  std::unique_ptr<AttitudeRos> node_;
};

}  // namespace quadruped_attitude

PLUGINLIB_EXPORT_CLASS(quadruped_attitude::AttitudeNodelet, nodelet::Nodelet)

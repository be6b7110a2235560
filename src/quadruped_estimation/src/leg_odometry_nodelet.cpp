// quadruped_estimation/LegOdometryNodelet: the LegOdometryNode class inside a nodelet manager.
#include "leg_odometry_node.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

namespace quadruped_estimation
{
class LegOdometryNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      node_ = std::make_unique<LegOdometryNode>(getMTNodeHandle(), getMTPrivateNodeHandle(), getName());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }
  std::unique_ptr<LegOdometryNode> node_;
};
}  // namespace quadruped_estimation

PLUGINLIB_EXPORT_CLASS(quadruped_estimation::LegOdometryNodelet, nodelet::Nodelet)

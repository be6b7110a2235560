// The same GaitRos as gait_node, loadable into a nodelet manager (zero-copy loop with ik/attitude).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "quadruped_gait/gait_ros.h"

namespace quadruped_gait
{
class GaitNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      node_ = std::make_unique<GaitRos>(getMTNodeHandle(), getMTPrivateNodeHandle());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("gait nodelet: %s", e.what());
      throw;
    }
  }
  std::unique_ptr<GaitRos> node_;
};
}  // namespace quadruped_gait

PLUGINLIB_EXPORT_CLASS(quadruped_gait::GaitNodelet, nodelet::Nodelet)

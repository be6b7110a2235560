// quadruped_assist/ForceFollowerNodelet: the ForceFollowerRos class inside a nodelet manager.
#include "force_follower_ros.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

namespace quadruped_assist
{
class ForceFollowerNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      node_ = std::make_unique<ForceFollowerRos>(getMTNodeHandle(), getMTPrivateNodeHandle(), getName());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }
  std::unique_ptr<ForceFollowerRos> node_;
};
}  // namespace quadruped_assist

PLUGINLIB_EXPORT_CLASS(quadruped_assist::ForceFollowerNodelet, nodelet::Nodelet)

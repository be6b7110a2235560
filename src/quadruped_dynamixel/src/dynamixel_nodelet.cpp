// quadruped_dynamixel/DynamixelNodelet: the DynamixelNode class inside a nodelet manager.
#include "dynamixel_node.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

namespace quadruped_dynamixel
{
class DynamixelNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      node_ = std::make_unique<DynamixelNode>(getMTNodeHandle(), getMTPrivateNodeHandle(), getName());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }
  std::unique_ptr<DynamixelNode> node_;
};
}  // namespace quadruped_dynamixel

PLUGINLIB_EXPORT_CLASS(quadruped_dynamixel::DynamixelNodelet, nodelet::Nodelet)

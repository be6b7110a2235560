// quadruped_assist/CommandMuxNodelet: the CommandMuxRos class inside a nodelet manager.
#include "command_mux_ros.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

namespace quadruped_assist
{
class CommandMuxNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      node_ = std::make_unique<CommandMuxRos>(getMTNodeHandle(), getMTPrivateNodeHandle(), getName());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }
  std::unique_ptr<CommandMuxRos> node_;
};
}  // namespace quadruped_assist

PLUGINLIB_EXPORT_CLASS(quadruped_assist::CommandMuxNodelet, nodelet::Nodelet)

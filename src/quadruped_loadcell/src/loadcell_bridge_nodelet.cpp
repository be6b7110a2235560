// quadruped_loadcell/LoadcellBridgeNodelet: the LoadcellBridge class inside a nodelet manager.
#include "loadcell_bridge.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

namespace quadruped_loadcell
{
class LoadcellBridgeNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      node_ = std::make_unique<LoadcellBridge>(getMTNodeHandle(), getMTPrivateNodeHandle(), getName());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }
  std::unique_ptr<LoadcellBridge> node_;
};
}  // namespace quadruped_loadcell

PLUGINLIB_EXPORT_CLASS(quadruped_loadcell::LoadcellBridgeNodelet, nodelet::Nodelet)

// quadruped_ik/IkNodelet: the IkRos class inside a nodelet manager (zero-copy with gait/sim).
#include "quadruped_ik/ik_ros.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

namespace quadruped_ik
{
class IkNodelet : public nodelet::Nodelet
{
private:
  void onInit() override
  {
    try
    {
      node_ = std::make_unique<IkRos>(getMTNodeHandle(), getMTPrivateNodeHandle(), getName());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }
  std::unique_ptr<IkRos> node_;
};
}  // namespace quadruped_ik

PLUGINLIB_EXPORT_CLASS(quadruped_ik::IkNodelet, nodelet::Nodelet)

// quadruped_ik/IkNodelet: the IkNode class inside a nodelet manager (zero-copy with gait/sim).
#include "ik_node.h"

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
      node_ = std::make_unique<IkNode>(getMTNodeHandle(), getMTPrivateNodeHandle(), getName());
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }
  std::unique_ptr<IkNode> node_;
};
}  // namespace quadruped_ik

PLUGINLIB_EXPORT_CLASS(quadruped_ik::IkNodelet, nodelet::Nodelet)

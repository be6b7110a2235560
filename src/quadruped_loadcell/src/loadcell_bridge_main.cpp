// loadcell_bridge: the LoadcellBridge class as a stand-alone process (the same class is the nodelet).
#include "loadcell_bridge.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "loadcell_bridge");
  try
  {
    quadruped_loadcell::LoadcellBridge node(ros::NodeHandle(), ros::NodeHandle("~"), ros::this_node::getName());
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}

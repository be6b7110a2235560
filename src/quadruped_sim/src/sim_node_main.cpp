// sim_node: the SimRos class as a stand-alone process (the same class is the quadruped_sim/SimNodelet).
#include "sim_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "sim_node");
  try
  {
    quadruped_sim::SimRos node(ros::NodeHandle(), ros::NodeHandle("~"), ros::getGlobalCallbackQueue());
    node.run([] {
      return ros::ok();
    });
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("sim_node: %s", e.what());
    return 1;
  }
  return 0;
}

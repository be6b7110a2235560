// command_mux: the CommandMuxRos class as a stand-alone process (the same class is the CommandMuxNodelet).
#include "command_mux_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "command_mux");
  try
  {
    quadruped_assist::CommandMuxRos node(ros::NodeHandle(), ros::NodeHandle("~"), ros::this_node::getName());
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}

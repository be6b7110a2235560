// dynamixel_node: the DynamixelNode class as a stand-alone process (the same class is the DynamixelNodelet).
#include "dynamixel_node.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "dynamixel_node");
  try
  {
    quadruped_dynamixel::DynamixelNode node(ros::NodeHandle(), ros::NodeHandle("~"), ros::this_node::getName());
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}

// Trivial lockstep controller for the benchmark: answers every /joint_states with a /joint_commands
// of the same stamp that holds the first positions it received. No computation, so the measured
// real-time factor is the simulator's plus the ROS round trip.
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

namespace
{
ros::Publisher pub;
sensor_msgs::JointState cmd;
bool have = false;

void onState(const sensor_msgs::JointState::ConstPtr& msg)
{
  if (!have)
  {
    cmd.name = msg->name;
    cmd.position = msg->position;
    have = true;
  }
  cmd.header.stamp = msg->header.stamp;
  pub.publish(cmd);
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "echo_controller");
  ros::NodeHandle nh;
  pub = nh.advertise<sensor_msgs::JointState>("joint_commands", 10);
  const ros::Subscriber sub = nh.subscribe("joint_states", 10, onState, ros::TransportHints().tcpNoDelay());
  ros::spin();
  return 0;
}

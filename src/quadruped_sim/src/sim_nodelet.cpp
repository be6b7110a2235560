// quadruped_sim/SimNodelet: the SimRos class inside a nodelet manager, so that sim, gait, ik and the
// attitude filter pass messages as shared pointers. The manager runs callbacks on a thread pool, but this
// ODE build has no thread-local storage (docs/architecture.md, Simulator): the nodelet owns one thread that builds the
// simulator, steps it and services a private callback queue, so every ODE call and the /joint_commands
// callback run there.
#include "sim_ros.h"

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <atomic>
#include <exception>
#include <future>
#include <memory>
#include <thread>

namespace quadruped_sim
{
class SimNodelet : public nodelet::Nodelet
{
public:
  ~SimNodelet() override
  {
    stop_ = true;
    if (thread_.joinable())
      thread_.join();
  }

private:
  void onInit() override
  {
    ros::NodeHandle nh(getNodeHandle()), pnh(getPrivateNodeHandle());
    nh.setCallbackQueue(&queue_);
    pnh.setCallbackQueue(&queue_);
    // Construct on the step thread (ODE calls included); a bad parameter fails onInit with its message.
    std::promise<void> started;
    std::future<void> result = started.get_future();
    thread_ = std::thread([this, nh, pnh, &started] {
      std::unique_ptr<SimRos> sim;
      try
      {
        sim = std::make_unique<SimRos>(nh, pnh, &queue_);
        started.set_value();
      }
      catch (...)
      {
        started.set_exception(std::current_exception());
        return;
      }
      sim->run([this] {
        return !stop_ && ros::ok();
      });
    });
    try
    {
      result.get();
    }
    catch (const std::exception& e)
    {
      NODELET_FATAL("%s", e.what());
      thread_.join();
      throw;
    }
  }

  ros::CallbackQueue queue_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};
}  // namespace quadruped_sim

PLUGINLIB_EXPORT_CLASS(quadruped_sim::SimNodelet, nodelet::Nodelet)

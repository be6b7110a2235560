cmake_minimum_required(VERSION 3.10)
project(quadruped_assist)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs diagnostic_updater geometry_msgs nodelet pluginlib
                                        quadruped_common quadruped_msgs roscpp std_msgs std_srvs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater geometry_msgs nodelet quadruped_common quadruped_msgs roscpp
                 std_msgs std_srvs)

set(warnings -Wall -Wextra -Werror)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# ROS-free core: filters, admittance, follower state machine, command mux.
add_library(${PROJECT_NAME}_core src/command_mux.cpp src/filters.cpp src/force_follower.cpp)
target_compile_features(${PROJECT_NAME}_core PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${warnings})
target_link_libraries(${PROJECT_NAME}_core ${quadruped_common_LIBRARIES})

# ROS wrappers (one class each) as one nodelet library; the executables are 5-line mains.
add_library(${PROJECT_NAME}_nodelet src/command_mux_nodelet.cpp src/command_mux_ros.cpp
                                    src/force_follower_nodelet.cpp src/force_follower_ros.cpp)
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE ${warnings})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})

add_executable(force_follower src/force_follower_main.cpp)
target_compile_options(force_follower PRIVATE ${warnings})
target_link_libraries(force_follower ${PROJECT_NAME}_nodelet ${catkin_LIBRARIES})

add_executable(command_mux src/command_mux_main.cpp)
target_compile_options(command_mux PRIVATE ${warnings})
target_link_libraries(command_mux ${PROJECT_NAME}_nodelet ${catkin_LIBRARIES})

# Benchmark (not a test): follower update and mux selection cost.
add_executable(assist_benchmark bench/assist_benchmark.cpp)
target_compile_options(assist_benchmark PRIVATE ${warnings})
target_link_libraries(assist_benchmark ${PROJECT_NAME}_core)

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS assist_benchmark command_mux force_follower RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_${PROJECT_NAME} test/main.cpp test/test_command_mux.cpp test/test_filters.cpp
                   test/test_force_follower.cpp)
  target_compile_options(test_${PROJECT_NAME} PRIVATE ${warnings})
  target_link_libraries(test_${PROJECT_NAME} ${PROJECT_NAME}_core)
  # Nodes with real topics (the tests drive /clock: sim time, assertions on stamps).
  add_rostest(test/force_follower.test)
  add_rostest(test/force_follower_nodelet.test)
  add_rostest(test/command_mux.test)
  add_rostest(test/command_mux_nodelet.test)
  add_rostest(test/command_mux_stamped.test)
endif()

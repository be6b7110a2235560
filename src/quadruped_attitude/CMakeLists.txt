cmake_minimum_required(VERSION 3.10)
project(quadruped_attitude)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs diagnostic_updater nodelet pluginlib roscpp sensor_msgs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater nodelet pluginlib roscpp sensor_msgs
  DEPENDS EIGEN3
)

set(WARNINGS -Wall -Wextra -Werror)

# ROS-free core: filter, MPU-9250 driver, calibration.
add_library(${PROJECT_NAME} src/attitude_filter.cpp src/calibration.cpp src/linux_i2c.cpp src/mpu9250.cpp)
target_compile_features(${PROJECT_NAME} PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME} PRIVATE ${WARNINGS})
target_include_directories(${PROJECT_NAME} PUBLIC include)
target_include_directories(${PROJECT_NAME} SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS})

install(TARGETS ${PROJECT_NAME} ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_attitude_filter test/test_attitude_filter.cpp)
  target_compile_options(test_attitude_filter PRIVATE ${WARNINGS})
  target_link_libraries(test_attitude_filter ${PROJECT_NAME})
  catkin_add_gtest(test_mpu9250 test/test_mpu9250.cpp)
  target_compile_options(test_mpu9250 PRIVATE ${WARNINGS})
  target_link_libraries(test_mpu9250 ${PROJECT_NAME})
endif()

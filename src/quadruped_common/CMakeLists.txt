cmake_minimum_required(VERSION 3.10)
project(quadruped_common)

find_package(catkin REQUIRED COMPONENTS roscpp)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}
  CATKIN_DEPENDS roscpp)

set(warnings -Wall -Wextra -Werror)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})  # ros_params.h

# ROS-free: angles, file reads, validators, joint-name index. ros_params.h is header-only (ROS side).
add_library(${PROJECT_NAME} src/angles.cpp src/files.cpp src/joint_index.cpp src/latency_stats.cpp src/validate.cpp)
target_compile_features(${PROJECT_NAME} PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME} PRIVATE ${warnings})

install(TARGETS ${PROJECT_NAME} ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_${PROJECT_NAME} test/test_main.cpp test/test_angles.cpp test/test_files.cpp test/test_joint_index.cpp
                   test/test_latency_stats.cpp test/test_validate.cpp)
  target_compile_options(test_${PROJECT_NAME} PRIVATE ${warnings})
  target_link_libraries(test_${PROJECT_NAME} ${PROJECT_NAME})
endif()

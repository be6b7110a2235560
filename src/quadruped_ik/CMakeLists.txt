cmake_minimum_required(VERSION 3.10)
project(quadruped_ik)

find_package(catkin REQUIRED COMPONENTS diagnostic_msgs diagnostic_updater kdl_parser nodelet pluginlib
                                        quadruped_common quadruped_msgs roscpp sensor_msgs)
find_package(Eigen3 REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater kdl_parser nodelet quadruped_common quadruped_msgs roscpp
                 sensor_msgs
  DEPENDS EIGEN3 orocos_kdl urdfdom)

set(warnings -Wall -Wextra -Werror)
include_directories(include)
include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS}
                    ${urdfdom_INCLUDE_DIRS})

# ROS-free core: leg chains from the URDF, KDL FK/IK, closed-form cross-check, per-cycle logic.
add_library(${PROJECT_NAME}_core src/closed_form_leg.cpp src/ik_cycle.cpp src/leg_kinematics.cpp)
target_compile_features(${PROJECT_NAME}_core PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME}_core PRIVATE ${warnings})
target_link_libraries(${PROJECT_NAME}_core ${kdl_parser_LIBRARIES} ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES}
                      ${quadruped_common_LIBRARIES})

# ROS wrapper (one class) as a nodelet library; ik_node is a 5-line main around the same class.
add_library(${PROJECT_NAME}_nodelet src/ik_nodelet.cpp src/ik_ros.cpp)
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE ${warnings})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_core ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_nodelet ${catkin_EXPORTED_TARGETS})

add_executable(ik_node src/ik_node.cpp)
target_compile_options(ik_node PRIVATE ${warnings})
target_link_libraries(ik_node ${PROJECT_NAME}_nodelet ${catkin_LIBRARIES})

# Benchmark (not a test): IK time per control cycle, KDL vs closed form.
add_executable(ik_benchmark bench/ik_benchmark.cpp)
target_compile_options(ik_benchmark PRIVATE ${warnings})
target_include_directories(ik_benchmark SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(ik_benchmark ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ik_benchmark ik_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(quadruped_description REQUIRED)
  find_package(rostest REQUIRED)
  set(urdf_path "${quadruped_description_SOURCE_PREFIX}/urdf/quadruped.urdf")
  set(stance_path "${quadruped_description_SOURCE_PREFIX}/config/nominal_stance.yaml")

  catkin_add_gtest(test_${PROJECT_NAME} test/test_main.cpp test/test_closed_form.cpp test/test_ik_cycle.cpp
                   test/test_leg_kinematics.cpp)
  target_compile_options(test_${PROJECT_NAME} PRIVATE ${warnings})
  target_compile_definitions(test_${PROJECT_NAME} PRIVATE URDF_PATH="${urdf_path}" STANCE_PATH="${stance_path}")
  target_include_directories(test_${PROJECT_NAME} SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_${PROJECT_NAME} ${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES})

  # The node test with only /robot_description here; with quadruped_bringup's ik.yaml (node and
  # nodelet) in quadruped_bringup/test/, which runs this test_ik_node too.
  add_rostest_gtest(test_ik_node test/ik_node_defaults.test test/test_ik_node.cpp)
  target_compile_options(test_ik_node PRIVATE ${warnings})
  target_link_libraries(test_ik_node ${PROJECT_NAME}_core ${catkin_LIBRARIES})
  add_dependencies(test_ik_node ${catkin_EXPORTED_TARGETS})
endif()

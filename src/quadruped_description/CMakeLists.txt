cmake_minimum_required(VERSION 3.10)
project(quadruped_description)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY config launch rviz urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(kdl_parser REQUIRED)
  find_package(orocos_kdl REQUIRED)
  find_package(urdfdom REQUIRED)
  find_package(Eigen3 REQUIRED)
  find_package(yaml-cpp REQUIRED)
  catkin_add_gtest(test_urdf test/test_urdf.cpp)
  target_compile_features(test_urdf PRIVATE cxx_std_17)
  target_compile_options(test_urdf PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(test_urdf PRIVATE URDF_PATH="${PROJECT_SOURCE_DIR}/urdf/quadruped.urdf"
                             STANCE_PATH="${PROJECT_SOURCE_DIR}/config/nominal_stance.yaml")
  target_include_directories(test_urdf SYSTEM PRIVATE ${kdl_parser_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS}
                             ${urdfdom_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${YAML_CPP_INCLUDE_DIR})
  target_link_libraries(test_urdf ${kdl_parser_LIBRARIES} ${orocos_kdl_LIBRARIES} ${urdfdom_LIBRARIES} ${YAML_CPP_LIBRARIES})
  add_rostest(test/display.test)
endif()

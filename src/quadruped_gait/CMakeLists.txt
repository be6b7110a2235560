cmake_minimum_required(VERSION 3.10)
project(quadruped_gait)

find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES quadruped_gait_core
  DEPENDS EIGEN3
)

add_library(quadruped_gait_core src/command_filter.cpp src/foot_trajectory.cpp src/gait_controller.cpp
                                src/heading.cpp src/phase_generator.cpp)
target_compile_features(quadruped_gait_core PUBLIC cxx_std_17)
target_compile_options(quadruped_gait_core PRIVATE -Wall -Wextra -Werror)
target_include_directories(quadruped_gait_core PUBLIC include)
target_include_directories(quadruped_gait_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS})

install(TARGETS quadruped_gait_core ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION} RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_gait_core test/main.cpp test/test_phase_generator.cpp test/test_foot_trajectory.cpp
                   test/test_command_heading.cpp test/test_gait_controller.cpp)
  target_compile_options(test_gait_core PRIVATE -Wall -Wextra -Werror)
  target_link_libraries(test_gait_core quadruped_gait_core)
endif()

cmake_minimum_required(VERSION 3.0.2)
project(minitask5)

find_package(catkin REQUIRED)

catkin_python_setup()

catkin_package()

catkin_install_python(PROGRAMS
  scripts/benchmark
  scripts/demo_drive
  scripts/evaluate
  scripts/explorer
  scripts/fake_move_base
  scripts/map_publisher
  scripts/navigator
  scripts/sim
  scripts/serve_map
  scripts/tune
  scripts/record_sim_bag
  scripts/sim_snapshot
  scripts/world_to_map
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

install(DIRECTORY config launch worlds
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

# the real laser bag that `benchmark bags` reads (the rest of test/data serves the tests only)
install(FILES test/data/bags/pioneer_hokuyo_corridor.bag
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test/data/bags
)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB MINITASK5_ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} test/rostest/*.test)
  foreach(test_file ${MINITASK5_ROSTESTS})
    add_rostest(${test_file})
  endforeach()
endif()

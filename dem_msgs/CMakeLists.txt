cmake_minimum_required(VERSION 3.20)
project(dem_msgs)

# Built against the ROS 2 Jazzy wheels from PyPI (ros-jazzy-*), not a sourced /opt/ros
# install. The wheels need three workarounds, numbered below (1 is in pyproject.toml).

find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)

# Workaround 2: the wheels install into the interpreter's prefix (the venv). Find it from
# rosidl_pycommon (<prefix>/lib/pythonX.Y/site-packages/rosidl_pycommon/__init__.py) and put
# it on CMAKE_PREFIX_PATH and AMENT_PREFIX_PATH: ament's typesupport discovery only looks there.
execute_process(
  COMMAND "${Python3_EXECUTABLE}" -c
    "import pathlib, rosidl_pycommon; print(pathlib.Path(rosidl_pycommon.__file__).resolve().parents[4])"
  OUTPUT_VARIABLE ROS_WHEELS_PREFIX
  OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _ros_prefix_result)
if(NOT _ros_prefix_result EQUAL 0 OR NOT IS_DIRECTORY "${ROS_WHEELS_PREFIX}/share")
  message(FATAL_ERROR
    "dem_msgs: cannot find the ROS wheels from ${Python3_EXECUTABLE}; install the "
    "build requirements (make setup does) into that interpreter's environment.")
endif()
list(PREPEND CMAKE_PREFIX_PATH "${ROS_WHEELS_PREFIX}")
if(DEFINED ENV{AMENT_PREFIX_PATH} AND NOT "$ENV{AMENT_PREFIX_PATH}" STREQUAL "")
  set(ENV{AMENT_PREFIX_PATH} "${ROS_WHEELS_PREFIX}:$ENV{AMENT_PREFIX_PATH}")
else()
  set(ENV{AMENT_PREFIX_PATH} "${ROS_WHEELS_PREFIX}")
endif()

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)

# Workaround 3: the wheels' exported <pkg>__rosidl_generator_py targets carry the include
# dirs of the machine that built the wheels; point them at this interpreter's headers.
get_property(_imported_targets DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_target IN LISTS _imported_targets)
  if(_target MATCHES "__rosidl_generator_py$")
    set_target_properties(${_target} PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${Python3_INCLUDE_DIRS};${Python3_NumPy_INCLUDE_DIRS}")
  endif()
endforeach()

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ImpactEnergyGrid.msg"
  "msg/SoundLevel.msg"
  "msg/SoundLevels.msg"
  "msg/TwinStatus.msg"
  "msg/LinerLife.msg"
  DEPENDENCIES builtin_interfaces geometry_msgs std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

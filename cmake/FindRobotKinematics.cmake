# Finds what nullspace's robot models need (Debian: liborocos-kdl-dev,
# liburdfdom-dev) through pkg-config and defines one target,
# RobotKinematics::RobotKinematics: Orocos KDL (kinematics, dynamics) and
# urdfdom (the URDF parser, with console_bridge).
include(FindPackageHandleStandardArgs)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(NULLSPACE_OROCOS_KDL QUIET IMPORTED_TARGET GLOBAL orocos-kdl)
  pkg_check_modules(NULLSPACE_URDFDOM QUIET IMPORTED_TARGET GLOBAL urdfdom)
endif()
find_package_handle_standard_args(RobotKinematics
  REQUIRED_VARS NULLSPACE_OROCOS_KDL_FOUND NULLSPACE_URDFDOM_FOUND
  REASON_FAILURE_MESSAGE
    "needs pkg-config files orocos-kdl and urdfdom (liborocos-kdl-dev, liburdfdom-dev)")
if(RobotKinematics_FOUND AND NOT TARGET RobotKinematics::RobotKinematics)
  add_library(RobotKinematics::RobotKinematics INTERFACE IMPORTED GLOBAL)
  set_target_properties(RobotKinematics::RobotKinematics PROPERTIES
    INTERFACE_LINK_LIBRARIES "PkgConfig::NULLSPACE_OROCOS_KDL;PkgConfig::NULLSPACE_URDFDOM")
endif()

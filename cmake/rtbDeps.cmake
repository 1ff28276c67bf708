# Debian libraries without a usable CMake package, as imported targets: OpenVDB (its Find
# module would replace TBB's own package) and Teem (its TeemConfig.cmake has no targets).
# Included by the project and by the installed package (rtbConfig.cmake).
if(NOT TARGET rtb_deps::openvdb)
  find_package(Imath CONFIG REQUIRED) # OpenVDB's half floats
  find_path(RTB_OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
  find_library(RTB_OPENVDB_LIBRARY openvdb REQUIRED)
  add_library(rtb_deps::openvdb UNKNOWN IMPORTED)
  set_target_properties(rtb_deps::openvdb PROPERTIES
    IMPORTED_LOCATION ${RTB_OPENVDB_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${RTB_OPENVDB_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES "TBB::tbb;Imath::Imath")
endif()
if(NOT TARGET rtb_deps::teem)
  find_path(RTB_TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
  find_library(RTB_TEEM_LIBRARY teem REQUIRED)
  add_library(rtb_deps::teem UNKNOWN IMPORTED)
  set_target_properties(rtb_deps::teem PROPERTIES
    IMPORTED_LOCATION ${RTB_TEEM_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${RTB_TEEM_INCLUDE_DIR})
endif()

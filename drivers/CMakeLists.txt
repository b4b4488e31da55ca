# Implementations of hal/. Each subfolder is one driver library (lrnav_drv_<name>),
# added when present. A driver registers its library for the firmware with
#   set_property(GLOBAL APPEND PROPERTY LRNAV_DRIVER_LIBS lrnav_drv_<name>)
file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child IN LISTS children)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()

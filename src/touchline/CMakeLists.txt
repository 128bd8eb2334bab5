# Modules in layering order (doc/architecture.md): a module links only
# modules listed before it. A module folder is added once it has a CMakeLists.txt.
set(TOUCHLINE_MODULES
  util math video geometry calib detect team track pose events tagging
  io metrics render pipeline batch server)

add_subdirectory(testing)

set(TOUCHLINE_ALL_LIBS "")
foreach(module IN LISTS TOUCHLINE_MODULES)
  if(module STREQUAL "server" AND NOT TOUCHLINE_SERVER_ENABLED)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
    list(APPEND TOUCHLINE_ALL_LIBS touchline::${module})
  endif()
endforeach()

# The layering above, enforced: a module including a module it does not
# list in MODULES, or one above it, stops the configure (cmake/TouchlineLayering.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/TouchlineLayering.cmake)
touchline_check_layering(${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(exe)
set(TOUCHLINE_ALL_LIBS ${TOUCHLINE_ALL_LIBS} PARENT_SCOPE)

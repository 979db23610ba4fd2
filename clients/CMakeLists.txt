# Client programs and libraries (HTTP CLI, C++ and Python clients, DDS client).
# Each client folder adds its own CMakeLists.txt.
file(GLOB _client_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_d ${_client_dirs})
  if(IS_DIRECTORY ${_d} AND EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()

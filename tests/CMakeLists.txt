# Each area owns a folder of tests; a folder is added once it has a CMakeLists.txt.
foreach(area unit regression validation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

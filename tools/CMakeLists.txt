# Offline tools: the rig toolkit (tools/rig) and the evolver (tools/evolver).
# Each subfolder that exists is one library plus its programs.
foreach(_part rig evolver)  # tools/bank is added by the top level
  if(EXISTS "${CMAKE_CURRENT_LIST_DIR}/${_part}/CMakeLists.txt")
    add_subdirectory(${_part})
  endif()
endforeach()

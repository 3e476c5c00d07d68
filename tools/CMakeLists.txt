# Offline tools: the rig toolkit (tools/rig) and the evolver (tools/evolver), each one
# library plus its programs (tools/bank is added by the top level).
add_subdirectory(rig)
add_subdirectory(evolver)

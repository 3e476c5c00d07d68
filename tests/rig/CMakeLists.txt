# tests/rig — the rig toolkit (tools/rig). The CPU deformer's own test is in
# tests/runtime/ (it needs only the runtime and GLM).
mien_add_test(mien_rig_tests
  SOURCES head_test.cpp head_facs_test.cpp head_symmetry_test.cpp gltf_test.cpp assets_test.cpp broken_files_test.cpp render_test.cpp validator_test.cpp cli_test.cpp
          arkit_rigs_test.cpp hostile_gltf_test.cpp
  LIBS mien::rig nlohmann_json::nlohmann_json)
# Three unity files (docs/reliability.md, "CI time"); a group holds files whose
# file-local helpers (head(), lip_corner(), kAssets, ...) do not share names.
if(MIEN_UNITY_BUILD)
  set_target_properties(mien_rig_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(head_test.cpp arkit_rigs_test.cpp gltf_test.cpp broken_files_test.cpp
    PROPERTIES UNITY_GROUP rig_a)
  set_source_files_properties(head_facs_test.cpp assets_test.cpp render_test.cpp PROPERTIES UNITY_GROUP rig_b)
  set_source_files_properties(head_symmetry_test.cpp cli_test.cpp hostile_gltf_test.cpp validator_test.cpp
    PROPERTIES UNITY_GROUP rig_c)
endif()
find_package(GIF REQUIRED)
target_link_libraries(mien_rig_tests PRIVATE GIF::GIF)
if(TARGET mien-evolver)
  add_dependencies(mien_rig_tests mien-evolver)  # cli_test runs `mien-evolver render`
endif()

# tools/evolver — the offline evolver: mien::evolver_core (library, src/), the studio
# (mien::studio, studio/) and the mien-evolver command-line program (cli/).
file(GLOB _core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/src/*.cpp")
if(_core_sources)
  add_library(mien_evolver_core STATIC ${_core_sources})
  add_library(mien::evolver_core ALIAS mien_evolver_core)
  target_include_directories(mien_evolver_core PUBLIC "${CMAKE_CURRENT_LIST_DIR}/include")
  target_link_libraries(mien_evolver_core
    PUBLIC mien::runtime mien::bank_writer nlohmann_json::nlohmann_json
    PRIVATE PkgConfig::FANN PkgConfig::SQLITE3 mien::warnings)
  if(TARGET mien::rig)
    target_link_libraries(mien_evolver_core PUBLIC mien::rig)
  endif()
endif()

if(EXISTS "${CMAKE_CURRENT_LIST_DIR}/studio/CMakeLists.txt")
  add_subdirectory(studio)
endif()

file(GLOB _cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/cli/*.cpp")
add_executable(mien-evolver ${_cli_sources})
target_include_directories(mien-evolver PRIVATE "${CMAKE_CURRENT_LIST_DIR}/cli")
target_link_libraries(mien-evolver PRIVATE mien::runtime mien::bank_writer
  nlohmann_json::nlohmann_json mien::warnings)
foreach(_lib mien::evolver_core mien::rig mien::studio)
  if(TARGET ${_lib})
    target_link_libraries(mien-evolver PRIVATE ${_lib})
  endif()
endforeach()

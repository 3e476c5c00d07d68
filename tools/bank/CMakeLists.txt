# tools/bank — mien::bank_writer: the tools' side of the bank contract (writing,
# reading back, atomic saving, JSON through the schema). FlatBuffers only, so the
# runtime's own tests and benchmarks can make banks even without the other tools.
add_library(mien_bank_writer STATIC src/writer.cpp src/json.cpp src/prototypes.cpp)
add_library(mien::bank_writer ALIAS mien_bank_writer)
mien_unity(mien_bank_writer)
target_include_directories(mien_bank_writer PUBLIC "${CMAKE_CURRENT_LIST_DIR}/include")
target_link_libraries(mien_bank_writer PUBLIC mien::runtime PRIVATE mien::schema flatbuffers::flatbuffers
  mien::warnings)
# The schema text is compiled in, so to-json works without flatc or the source tree.
set(MIEN_BANK_FBS "${MIEN_SCHEMA_DIR}/bank.fbs")
file(READ "${MIEN_BANK_FBS}" MIEN_BANK_FBS_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${MIEN_BANK_FBS}")
configure_file(src/schema_text.inc.in "${CMAKE_CURRENT_BINARY_DIR}/generated/schema_text.inc" @ONLY)
target_include_directories(mien_bank_writer PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

# Topic types: C++ generated from sunfleet.idl at build time into the build tree only.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Generated into gen/sunfleet/msg so that code includes <sunfleet/msg/sunfleet.h>.
set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(gen_dir ${gen_root}/sunfleet/msg)
set(gen_files
  ${gen_dir}/sunfleet.h
  ${gen_dir}/sunfleet.cxx
  ${gen_dir}/sunfleetPubSubTypes.h
  ${gen_dir}/sunfleetPubSubTypes.cxx)

add_custom_command(
  OUTPUT ${gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/sunfleet.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sunfleet.idl
  COMMENT "fastddsgen sunfleet.idl"
  VERBATIM)

add_library(sunfleet_msgs ${gen_files})
add_library(sunfleet::msgs ALIAS sunfleet_msgs)
# Generated code is not ours: no project warnings, and SYSTEM so that its headers do not
# trip -Werror in the code that includes them.
target_compile_options(sunfleet_msgs PRIVATE -w)
target_include_directories(sunfleet_msgs SYSTEM PUBLIC ${gen_root})
target_link_libraries(sunfleet_msgs PUBLIC fastrtps fastcdr)

# The IDL text itself, for recordings and their exports (MCAP schemas): sunfleet::msg::idl_text.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sunfleet.idl SUNFLEET_IDL_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sunfleet.idl)
file(CONFIGURE OUTPUT ${gen_dir}/idl_text.hpp CONTENT "#pragma once
// Generated from idl/sunfleet.idl by idl/CMakeLists.txt.
#include <string_view>
namespace sunfleet::msg {
inline constexpr std::string_view idl_text = R\"sunfleet_idl(@SUNFLEET_IDL_TEXT@)sunfleet_idl\";
}
" @ONLY)

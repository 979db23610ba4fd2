# Compile options for project code only (never applied to dependencies).
add_library(vertiplan_options INTERFACE)
target_compile_options(vertiplan_options INTERFACE -Wall -Wextra -Wpedantic
  -Wno-unused-parameter)
# GCC 12 at -O3 reports -Wrestrict inside libstdc++'s std::string::insert
# (a known false positive, GCC bug 105329); it is not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(vertiplan_options INTERFACE -Wno-restrict)
endif()
if(VERTIPLAN_WERROR)
  target_compile_options(vertiplan_options INTERFACE -Werror)
endif()
target_include_directories(vertiplan_options INTERFACE ${PROJECT_SOURCE_DIR}
  ${PROJECT_BINARY_DIR}/generated)
if(VERTIPLAN_SANITIZE)
  target_compile_options(vertiplan_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(vertiplan_options INTERFACE -fsanitize=address,undefined)
endif()

# Sources of a layer: every .cc below its folder. New files need no CMake edit.
function(vertiplan_glob_sources out dir)
  file(GLOB_RECURSE _srcs CONFIGURE_DEPENDS ${dir}/*.cc)
  set(${out} ${_srcs} PARENT_SCOPE)
endfunction()

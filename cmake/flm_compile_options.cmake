# Compile options shared by every flm-fmu target.
#
# flm_warnings: warnings (as errors in the release tree) for our own code only; third-party
# headers come in as SYSTEM so they cannot trip them.
add_library(flm_warnings INTERFACE)
target_compile_options(flm_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wnon-virtual-dtor>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion>)
# Clang's -Wconversion also turns on -Wsign-conversion, which GCC's does not in C++: keep the
# clang trees (fuzz, tsan) to the same set of warnings as the GCC trees.
target_compile_options(flm_warnings INTERFACE $<$<COMPILE_LANG_AND_ID:CXX,Clang>:-Wno-sign-conversion>)
# GCC advises against -Werror together with sanitizers, so the sanitizer tree only warns.
if(FLM_WARNINGS_AS_ERRORS AND FLM_SANITIZE STREQUAL "")
  target_compile_options(flm_warnings INTERFACE -Werror)
endif()

# Reproducible builds: no absolute source paths in binaries or generated files.
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}=.)

if(NOT FLM_SANITIZE STREQUAL "")
  add_compile_options(-fsanitize=${FLM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${FLM_SANITIZE})
endif()

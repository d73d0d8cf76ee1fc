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

# Sanitizer trees: line tables only (-g1): the sanitizers' reports keep file:line in every frame,
# and the compile no longer writes full debug information for every template instance (a third of
# the sanitizer build's time in the Eigen-heavy files).
if(NOT FLM_SANITIZE STREQUAL "")
  add_compile_options(-fsanitize=${FLM_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${FLM_SANITIZE})
endif()

# flm_eigen_sanitize(<imported Eigen target>): in a tree with UndefinedBehaviorSanitizer, code that
# compiles Eigen's expression templates leaves out UBSan's null, alignment and object-size checks.
# They instrument every inlined coefficient access and double that code's compile time; the
# accesses themselves stay checked by AddressSanitizer (bounds, use after free, null pages), and
# UBSan's other checks (integer overflow, shifts, float casts, bounds of arrays, ...) stay on.
function(flm_eigen_sanitize eigen_target)
  if(FLM_SANITIZE MATCHES "undefined")
    set_property(TARGET ${eigen_target} APPEND PROPERTY INTERFACE_COMPILE_OPTIONS
      -fno-sanitize=null,alignment,object-size)
  endif()
endfunction()

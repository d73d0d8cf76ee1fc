add_subdirectory(design)
include(fmus.cmake)

add_subdirectory(design)
add_subdirectory(paper_designs)
include(fmus.cmake)

# Examples are added by their issues.
add_subdirectory(paper)
add_subdirectory(crosscheck)

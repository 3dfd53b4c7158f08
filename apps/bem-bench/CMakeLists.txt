# bem-bench: surface displacements above a gravity-loaded cavity, BEM against Kirsch and
# Mindlin (paper Fig. 5).
doline_add_executable(bem-bench SOURCES main.c options.c report.c LIBS doline::bem doline::plot doline::io)
target_include_directories(bem-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

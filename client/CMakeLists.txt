# connect2d: the command-line client. Local work links the library directly.
add_executable(connect2d
  main.cpp
  args.cpp
  files.cpp
  reconstruct_command.cpp
)
target_link_libraries(connect2d PRIVATE connect2d::core connect2d::io connect2d::warnings)
target_compile_definitions(connect2d PRIVATE CONNECT2D_VERSION="${PROJECT_VERSION}")

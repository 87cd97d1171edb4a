# connect2d: the command-line client. Local work links the library directly; with --server the
# reconstruct, image and video commands send their work to connect2d-server through
# connect2d::client (lib/), and `health` checks a server.
find_package(PkgConfig REQUIRED)
# As in server/: the Debian package ships cpp-httplib compiled, and its pkg-config file carries the
# feature macros the header must see to match the library's layout.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_subdirectory(lib)

add_executable(connect2d
  main.cpp
  args.cpp
  files.cpp
  reconstruct_command.cpp
  image_command.cpp
  video_command.cpp
  remote.cpp
  health_command.cpp
)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio video)
target_link_libraries(connect2d PRIVATE connect2d::core connect2d::io connect2d::sampling connect2d::client
                      connect2d::warnings nlohmann_json::nlohmann_json Threads::Threads
                      opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_video)
target_compile_definitions(connect2d PRIVATE CONNECT2D_VERSION="${PROJECT_VERSION}")

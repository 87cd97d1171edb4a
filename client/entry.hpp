// The one place where a command's failures become a line on stderr and an exit status, shared by
// `connect2d` and by the programs it hands commands to (connect2d-video).
#pragma once

#include <string>
#include <vector>

namespace connect2d::cli {

// Makes glibc's allocator keep freed memory for reuse: blocks up to 32 MiB (the most it allows)
// come from the heap instead of fresh mappings, and up to 256 MiB freed at its top stay. A
// reconstruction allocates and frees buffers of a few to tens of MB stage after stage, and video
// frames come and go at the frame rate; served from fresh mappings, each page of each of them is
// a page fault (a quarter of the time of a 1M-point reconstruction). A fixed threshold also ends
// glibc's own adjustment, which made the speed depend on which buffer happened to be freed first.
// For a program that runs one job and exits, not for a long-lived daemon.
void keep_freed_memory();

// Runs `command` on `args` and maps what it throws to the documented exit statuses.
int run_reporting_errors(int (*command)(const std::vector<std::string>& args), const std::vector<std::string>& args);

// `connect2d video ARGS...`: replaces this process with connect2d-video ARGS..., installed next to
// connect2d. OpenCV's videoio loads about 250 shared libraries (GStreamer, FFmpeg, GDAL): linked
// into connect2d it cost every command, `connect2d health` included, 0.3-0.6 s and 60 MB of
// start-up. Only the program that decodes video links it. Returns only by throwing IoError.
int exec_video(const std::vector<std::string>& args);

}  // namespace connect2d::cli

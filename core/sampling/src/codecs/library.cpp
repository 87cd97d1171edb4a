#include "library.hpp"

#include <dlfcn.h>

#include "connect2d/sampling/sampling.hpp"

namespace connect2d::sampling::detail {

Library::Library(const char* soname, const char* format) : soname_(soname), format_(format) {
  // RTLD_LOCAL: the codec's symbols stay out of the global namespace, where OpenCV's own copy of
  // the same library (in the video program) could otherwise bind to them.
  handle_ = ::dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* why = ::dlerror();
    error_ = "cannot load the " + format_ + " decoder: " + (why != nullptr ? why : soname_);
  }
}

void* Library::symbol(const char* name) {
  if (handle_ == nullptr) return nullptr;
  void* f = ::dlsym(handle_, name);
  if (f == nullptr && error_.empty()) {
    error_ = "cannot load the " + format_ + " decoder: " + soname_ + " lacks " + name;
  }
  return f;
}

void throw_if_missing(const std::string& error) {
  if (!error.empty()) throw ImageError(ImageErrorCode::unsupported_format, error);
}

}  // namespace connect2d::sampling::detail

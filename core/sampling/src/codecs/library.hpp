// A codec library opened with dlopen() the first time a picture of its format is decoded.
//
// Each decoder resolves the functions it calls through one of these instead of linking the library,
// so that a program that decodes no picture loads none of them (`connect2d health`, `--version`),
// and so that an installation without one of them still decodes the other formats and refuses its
// own with a clear message.
#pragma once

#include <string>

namespace connect2d::sampling::detail {

class Library {
 public:
  // Opens `soname` (as the build found it, e.g. "libpng16.so.16"); `format` names the pictures it
  // decodes in error messages ("PNG").
  Library(const char* soname, const char* format);

  // The function `name`, or nullptr (and error() says so) when it is missing.
  template <typename Function>
  Function get(const char* name) {
    return reinterpret_cast<Function>(symbol(name));
  }

  // Empty when the library and every function asked for were found.
  const std::string& error() const { return error_; }

 private:
  void* symbol(const char* name);

  void* handle_ = nullptr;
  std::string soname_;
  std::string format_;
  std::string error_;
};

// Throws ImageError(unsupported_format) with `error` unless it is empty.
void throw_if_missing(const std::string& error);

// The table of functions `Api` (function pointers and a `std::string error`), filled once from
// `soname` by `bind(library, api)`; throws as throw_if_missing while anything is missing.
template <typename Api>
const Api& load_once(const char* soname, const char* format, void (*bind)(Library&, Api&)) {
  static const Api api = [&] {
    Library library(soname, format);
    Api a;
    bind(library, a);
    a.error = library.error();
    return a;
  }();
  throw_if_missing(api.error);
  return api;
}

}  // namespace connect2d::sampling::detail

// The struct `Type` with one member per C function FUNCTIONS(X) lists, typed from the library's own
// header, and `const Type& accessor()`, which loads them from `soname` on its first call.
#define CONNECT2D_DECLARE_FUNCTION(name) decltype(&::name) name = nullptr;
#define CONNECT2D_BIND_FUNCTION(name) api.name = library.get<decltype(&::name)>(#name);
#define CONNECT2D_CODEC_LIBRARY(Type, accessor, soname, format, FUNCTIONS)               \
  struct Type {                                                                          \
    FUNCTIONS(CONNECT2D_DECLARE_FUNCTION)                                                \
    std::string error;                                                                   \
  };                                                                                     \
  const Type& accessor() {                                                               \
    return ::connect2d::sampling::detail::load_once<Type>(                               \
        soname, format, [](::connect2d::sampling::detail::Library& library, Type& api) { \
          FUNCTIONS(CONNECT2D_BIND_FUNCTION)                                             \
        });                                                                              \
  }

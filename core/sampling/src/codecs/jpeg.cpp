// JPEG through libjpeg-turbo, as OpenCV's JPEG decoder asks for it, so that the pixels are those of
// cv::imdecode(IMREAD_UNCHANGED): gray as one channel, everything else as BGR (CMYK converted with
// OpenCV's formula), with libjpeg's defaults (accurate integer IDCT, fancy upsampling). A corrupt
// scan is decoded as libjpeg recovers it; its warnings and errors go to standard error as libjpeg
// prints them.
#include <csetjmp>
#include <cstdio>
#include <vector>

#include <jpeglib.h>

#include "codecs.hpp"
#include "library.hpp"

#ifndef CONNECT2D_JPEG_SONAME
#error "CONNECT2D_JPEG_SONAME: the soname of the libjpeg built against"
#endif

namespace connect2d::sampling::detail {
namespace {

// clang-format off
#define CONNECT2D_JPEG_FUNCTIONS(X) \
  X(jpeg_std_error) X(jpeg_CreateDecompress) X(jpeg_destroy_decompress) X(jpeg_mem_src) \
  X(jpeg_read_header) X(jpeg_start_decompress) X(jpeg_read_scanlines) X(jpeg_finish_decompress)
// clang-format on
CONNECT2D_CODEC_LIBRARY(Jpeg, jpeg, CONNECT2D_JPEG_SONAME, "JPEG", CONNECT2D_JPEG_FUNCTIONS)

struct ErrorManager {
  jpeg_error_mgr pub;  // first: libjpeg hands back a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
  volatile bool rows_read;  // every row decoded: an error after that keeps the picture
};

// libjpeg's error_exit must not return: the message is printed as libjpeg's default handler
// does, kept for the exception, and control goes back to the setjmp() in read_image.
void error_exit(j_common_ptr cinfo) {
  auto* errors = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->output_message)(cinfo);
  (*cinfo->err->format_message)(cinfo, errors->message);
  ::longjmp(errors->jump, 1);
}

// OpenCV's CMYK to BGR (utils.cpp, icvCvt_CMYK2BGR_8u_C4C3R), for Adobe's inverted CMYK as
// libjpeg returns it.
void cmyk_to_bgr(const JSAMPLE* cmyk, unsigned char* bgr, int width) {
  for (int i = 0; i < width; ++i, cmyk += 4, bgr += 3) {
    const int k = cmyk[3];
    bgr[2] = static_cast<unsigned char>(k - ((255 - cmyk[0]) * k >> 8));
    bgr[1] = static_cast<unsigned char>(k - ((255 - cmyk[1]) * k >> 8));
    bgr[0] = static_cast<unsigned char>(k - ((255 - cmyk[2]) * k >> 8));
  }
}

// Between setjmp() and the last libjpeg call only trivially destructible objects live, so that
// the longjmp() of an error skips no destructor.
bool read_image(const Jpeg& api, jpeg_decompress_struct& cinfo, ErrorManager& errors, std::string_view bytes,
                cv::Mat& out, std::vector<JSAMPLE>& row) {
  // An error once every row is in (jpeg_finish_decompress meeting a broken marker after a garbled
  // scan) keeps the picture, as OpenCV does.
  if (setjmp(errors.jump) != 0) return errors.rows_read;
  api.jpeg_CreateDecompress(&cinfo, JPEG_LIB_VERSION, sizeof cinfo);
  api.jpeg_mem_src(&cinfo, reinterpret_cast<const unsigned char*>(bytes.data()),
                   static_cast<unsigned long>(bytes.size()));
  if (api.jpeg_read_header(&cinfo, TRUE) != JPEG_HEADER_OK) return false;
  const bool colour = cinfo.num_components > 1;
  const bool cmyk = cinfo.num_components == 4;
  if (cmyk) {
    cinfo.out_color_space = JCS_CMYK;
  } else {
    cinfo.out_color_space = colour ? JCS_EXT_BGR : JCS_GRAYSCALE;
  }
  api.jpeg_start_decompress(&cinfo);
  out.create(static_cast<int>(cinfo.output_height), static_cast<int>(cinfo.output_width),
             colour ? CV_8UC3 : CV_8UC1);
  row.resize(static_cast<std::size_t>(cinfo.output_width) * 4);
  for (int y = 0; y < out.rows; ++y) {
    JSAMPROW target = cmyk ? row.data() : out.ptr(y);
    if (api.jpeg_read_scanlines(&cinfo, &target, 1) != 1) return false;
    if (cmyk) cmyk_to_bgr(row.data(), out.ptr(y), out.cols);
  }
  errors.rows_read = true;
  api.jpeg_finish_decompress(&cinfo);
  return true;
}

}  // namespace

void decode_jpeg(std::string_view bytes, cv::Mat& out) {
  const Jpeg& api = jpeg();
  jpeg_decompress_struct cinfo{};
  ErrorManager errors{};
  cinfo.err = api.jpeg_std_error(&errors.pub);
  errors.pub.error_exit = error_exit;
  std::vector<JSAMPLE> row;
  const bool decoded = read_image(api, cinfo, errors, bytes, out, row);
  api.jpeg_destroy_decompress(&cinfo);
  if (!decoded) fail_decode(ImageFormat::jpeg, errors.message);
}

}  // namespace connect2d::sampling::detail

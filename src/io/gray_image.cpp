#include "liraco/io/gray_image.hpp"

#include <png.h>
// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "liraco/util/input_error.hpp"

namespace liraco {
namespace {

constexpr std::uint8_t kPngSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
constexpr std::uint32_t kMaxSide = 100000;
// A radar image is at most a few thousand azimuths by some ten thousand bins (Boreas-RT: 400 x
// 6859); a header that claims more would have the decoder allocate gigabytes from a few bytes.
constexpr std::uint64_t kMaxPixels = 64ULL * 1024 * 1024;

bool plausible_size(std::uint64_t width, std::uint64_t height) {
  return width >= 1 && height >= 1 && width <= kMaxSide && height <= kMaxSide && width * height <= kMaxPixels;
}

std::uint32_t read_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

void check_size(std::uint32_t width, std::uint32_t height, const std::string& name) {
  if (!plausible_size(width, height))
    throw InputError(name, "image size " + std::to_string(width) + " x " + std::to_string(height) +
                               " is not a radar image");
}

// Signature and IHDR by hand: libpng's simplified API would silently convert other bit depths
// and colour types, which would be a silently wrong sweep. 8-bit colour is read only when its
// channels agree (a grey image saved as RGB); returns whether the file is colour.
bool check_png_header(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  if (read_be32(bytes.data() + 8) != 13 || std::memcmp(bytes.data() + 12, "IHDR", 4) != 0)
    throw InputError(name, "PNG has no IHDR header");
  const int bit_depth = bytes[24], colour_type = bytes[25];
  if (bit_depth != 8 || (colour_type != 0 && colour_type != 2 && colour_type != 6))
    throw InputError(name, "radar PNG must be 8-bit grayscale, found bit depth " + std::to_string(bit_depth) +
                               ", colour type " + std::to_string(colour_type));
  check_size(read_be32(bytes.data() + 16), read_be32(bytes.data() + 20), name);
  return colour_type != 0;
}

// A colour image's grey, if every pixel is grey (R = G = B, opaque).
std::vector<std::uint8_t> grey_of_colour(const std::vector<std::uint8_t>& rgba, const std::string& name) {
  std::vector<std::uint8_t> grey(rgba.size() / 4);
  for (std::size_t i = 0; i < grey.size(); ++i) {
    const std::uint8_t* p = rgba.data() + 4 * i;
    if (p[0] != p[1] || p[1] != p[2] || p[3] != 255)
      throw InputError(name, "colour PNG whose pixel " + std::to_string(i) +
                                 " is not grey: a radar image holds one power byte per pixel");
    grey[i] = p[0];
  }
  return grey;
}

GrayImage decode_png(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  const bool colour = check_png_header(bytes, name);
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
    throw InputError(name, std::string("cannot decode PNG: ") + image.message);
  image.format = colour ? PNG_FORMAT_RGBA : PNG_FORMAT_GRAY;
  GrayImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw InputError(name, "truncated or corrupt PNG: " + message);
  }
  out.pixels = colour ? grey_of_colour(pixels, name) : std::move(pixels);
  return out;
}

struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void on_jpeg_error(j_common_ptr info) {
  auto* error = reinterpret_cast<JpegError*>(info->err);
  (*info->err->format_message)(info, error->message);
  std::longjmp(error->jump, 1);
}

void on_jpeg_warning(j_common_ptr info, int level) {
  // A corrupt-data warning (level -1) means pixels were made up: a fault, not a sweep.
  if (level < 0) on_jpeg_error(info);
}

// libjpeg reports errors by longjmp: nothing with a destructor lives between setjmp and the calls.
bool decode_jpeg_into(const std::vector<std::uint8_t>& bytes, GrayImage& out, JpegError& error) {
  jpeg_decompress_struct info;
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = on_jpeg_error;
  error.manager.emit_message = on_jpeg_warning;
  if (setjmp(error.jump)) {
    jpeg_destroy_decompress(&info);
    return false;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  if (!plausible_size(info.image_width, info.image_height)) {
    std::snprintf(error.message, sizeof(error.message), "image size %u x %u is not a radar image",
                  info.image_width, info.image_height);
    jpeg_destroy_decompress(&info);
    return false;
  }
  info.out_color_space = JCS_GRAYSCALE;
  jpeg_start_decompress(&info);
  out.width = static_cast<int>(info.output_width);
  out.height = static_cast<int>(info.output_height);
  out.pixels.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = out.pixels.data() +
                   static_cast<std::size_t>(info.output_scanline) * static_cast<std::size_t>(out.width);
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return true;
}

GrayImage decode_jpeg(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  GrayImage out;
  JpegError error{};
  if (!decode_jpeg_into(bytes, out, error))
    throw InputError(name, std::string("cannot decode JPEG: ") + error.message);
  return out;
}

// libjpeg writes into a buffer it grows with malloc; it is freed here whatever happens.
bool encode_jpeg_into(const GrayImage& image, int quality, unsigned char*& buffer, unsigned long& size,
                      JpegError& error) {
  jpeg_compress_struct info;
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = on_jpeg_error;
  if (setjmp(error.jump)) {
    jpeg_destroy_compress(&info);
    return false;
  }
  jpeg_create_compress(&info);
  jpeg_mem_dest(&info, &buffer, &size);
  info.image_width = static_cast<JDIMENSION>(image.width);
  info.image_height = static_cast<JDIMENSION>(image.height);
  info.input_components = 1;
  info.in_color_space = JCS_GRAYSCALE;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, quality, TRUE);
  jpeg_start_compress(&info, TRUE);
  while (info.next_scanline < info.image_height) {
    JSAMPROW row = const_cast<std::uint8_t*>(image.pixels.data()) +
                   static_cast<std::size_t>(info.next_scanline) * static_cast<std::size_t>(image.width);
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  jpeg_destroy_compress(&info);
  return true;
}

}  // namespace

ImageFileType image_file_type(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() >= 33 && std::memcmp(bytes.data(), kPngSignature, 8) == 0) return ImageFileType::kPng;
  if (bytes.size() >= 4 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF)
    return ImageFileType::kJpeg;
  return ImageFileType::kUnknown;
}

GrayImage decode_gray_image(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  switch (image_file_type(bytes)) {
    case ImageFileType::kPng:
      return decode_png(bytes, name);
    case ImageFileType::kJpeg:
      return decode_jpeg(bytes, name);
    default:
      throw InputError(name, "not a PNG or JPEG file");
  }
}

std::vector<std::uint8_t> encode_gray_png(const GrayImage& image, const std::string& name) {
  png_image info;
  std::memset(&info, 0, sizeof(info));
  info.version = PNG_IMAGE_VERSION;
  info.width = static_cast<png_uint_32>(image.width);
  info.height = static_cast<png_uint_32>(image.height);
  info.format = PNG_FORMAT_GRAY;
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(info, size, 0, image.pixels.data(), 0, nullptr))
    throw InputError(name, std::string("cannot encode PNG: ") + info.message);
  std::vector<std::uint8_t> out(size);
  if (!png_image_write_to_memory(&info, out.data(), &size, 0, image.pixels.data(), 0, nullptr))
    throw InputError(name, std::string("cannot encode PNG: ") + info.message);
  out.resize(size);
  return out;
}

std::vector<std::uint8_t> encode_gray_jpeg(const GrayImage& image, int quality, const std::string& name) {
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  JpegError error{};
  const bool ok = encode_jpeg_into(image, quality, buffer, size, error);
  std::vector<std::uint8_t> out;
  if (ok) out.assign(buffer, buffer + size);
  std::free(buffer);
  if (!ok) throw InputError(name, std::string("cannot encode JPEG: ") + error.message);
  return out;
}

}  // namespace liraco

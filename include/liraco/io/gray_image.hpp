#pragma once
// 8-bit grey images in PNG (libpng) or JPEG (libjpeg-turbo), as radar polar images are stored.
#include <cstdint>
#include <string>
#include <vector>

namespace liraco {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // height x width, row-major
  std::uint8_t at(int row, int column) const {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(column)];
  }
};

enum class ImageFileType { kPng, kJpeg, kUnknown };
ImageFileType image_file_type(const std::vector<std::uint8_t>& bytes);  // by the signature

// Decodes a PNG or a JPEG. A PNG must be 8-bit greyscale (a radar image's power bytes; anything
// else would be converted, i.e. silently changed), or 8-bit colour whose every pixel is grey; a
// JPEG may be colour, decoded to its luma.
// Throws InputError naming `name` for anything else, a corrupt or truncated file, or a size beyond
// 100000 pixels a side or 64 Mi pixels in all.
GrayImage decode_gray_image(const std::vector<std::uint8_t>& bytes, const std::string& name);

std::vector<std::uint8_t> encode_gray_png(const GrayImage& image, const std::string& name);
std::vector<std::uint8_t> encode_gray_jpeg(const GrayImage& image, int quality, const std::string& name);

}  // namespace liraco

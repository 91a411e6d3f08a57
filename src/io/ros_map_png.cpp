// PNG images of map_server maps (io/ros_map.hpp), decoded with libpng's progressive-free reader.
//
// libpng reports errors by longjmp: the functions that call it (readHeader, readRaster) hold no
// object with a destructor, so the jump skips none; the C++ buffers live in parsePng's frame.
#include "arplace/base/error.hpp"
#include "arplace/io/ros_map.hpp"

#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>

namespace arplace::io {
namespace {

constexpr std::size_t kSignatureBytes = 8;

bool isPng(std::string_view bytes) {
  return bytes.size() >= kSignatureBytes &&
         png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, kSignatureBytes) == 0;
}

// The decoder's input and its first error message.
struct PngInput {
  const unsigned char* data = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;
  char message[256] = {};
  char warning[256] = {};  // the first warning: libpng explains some errors in one ("Image width
                           // exceeds user limit in IHDR" before "Invalid IHDR data")
};

extern "C" void pngReadBytes(png_structp png, png_bytep out, png_size_t length) {
  auto* in = static_cast<PngInput*>(png_get_io_ptr(png));
  if (in->size - in->pos < length) png_error(png, "truncated file");
  std::memcpy(out, in->data + in->pos, length);
  in->pos += length;
}

extern "C" void pngError(png_structp png, png_const_charp message) {
  auto* in = static_cast<PngInput*>(png_get_error_ptr(png));
  if (in->message[0] == '\0') std::snprintf(in->message, sizeof in->message, "%s", message);
  png_longjmp(png, 1);
}

extern "C" void pngWarning(png_structp png, png_const_charp message) {
  auto* in = static_cast<PngInput*>(png_get_error_ptr(png));
  if (in->warning[0] == '\0') std::snprintf(in->warning, sizeof in->warning, "%s", message);
}

// The decoded layout after libpng's transformations: 1 to 4 channels of 8 or 16 bits.
struct PngLayout {
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int channels = 0;
  int bitDepth = 0;
  std::size_t rowBytes = 0;
};

// Reads the header and sets the transformations (palette to RGB, grey below 8 bits to 8, tRNS to
// alpha, interlace passes). False on a libpng error (its message in the input).
bool readHeader(png_structp png, png_infop info, PngLayout& out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_user_limits(png, kMaxRosMapSide, kMaxRosMapSide);
  png_read_info(png, info);
  const int colourType = png_get_color_type(png, info);
  if (colourType == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colourType == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out.width = png_get_image_width(png, info);
  out.height = png_get_image_height(png, info);
  out.channels = png_get_channels(png, info);
  out.bitDepth = png_get_bit_depth(png, info);
  out.rowBytes = png_get_rowbytes(png, info);
  return true;
}

bool readRaster(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

GreyImage parsePng(std::string_view bytes, std::string_view source) {
  if (!isPng(bytes)) throw InvalidInput(source, "", "not a PNG image (no PNG signature)");
  PngInput in;
  in.data = reinterpret_cast<const unsigned char*>(bytes.data());
  in.size = bytes.size();
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &in, pngError, pngWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  struct Release {
    png_structp* png;
    png_infop* info;
    ~Release() {
      if (*png) png_destroy_read_struct(png, info ? info : nullptr, nullptr);
    }
  } release{&png, &info};
  if (!png || !info) throw InvalidInput(source, "", "cannot start the PNG decoder (out of memory)");
  png_set_read_fn(png, &in, pngReadBytes);
  const auto failed = [&](const char* what) {
    std::string problem = std::string("not a readable PNG image (") + what + ": " + in.message;
    if (in.warning[0] != '\0') problem += std::string("; ") + in.warning;
    return InvalidInput(source, "", problem + ")");
  };

  PngLayout layout;
  if (!readHeader(png, info, layout)) throw failed("header");
  const std::int64_t count = std::int64_t{layout.width} * std::int64_t{layout.height};
  if (count > kMaxRosMapCells)
    throw InvalidInput(source, "", std::to_string(layout.width) + " x " + std::to_string(layout.height) +
                                       " pixels, more than the limit of " + std::to_string(kMaxRosMapCells));
  const int bytesPerChannel = layout.bitDepth == 16 ? 2 : 1;
  if (layout.width < 1 || layout.height < 1 || layout.channels < 1 || layout.channels > 4 ||
      (layout.bitDepth != 8 && layout.bitDepth != 16) ||
      layout.rowBytes != std::size_t{layout.width} * static_cast<std::size_t>(layout.channels * bytesPerChannel))
    throw InvalidInput(source, "", "unsupported PNG layout (" + std::to_string(layout.channels) + " channels of " +
                                       std::to_string(layout.bitDepth) + " bits)");

  std::vector<unsigned char> raster(layout.rowBytes * layout.height);
  std::vector<png_bytep> rows(layout.height);
  for (png_uint_32 y = 0; y < layout.height; ++y) rows[y] = raster.data() + std::size_t{y} * layout.rowBytes;
  if (!readRaster(png, rows.data())) throw failed("raster");

  // Channels: grey, grey + alpha, RGB or RGBA.
  GreyImage image;
  image.width = static_cast<int>(layout.width);
  image.height = static_cast<int>(layout.height);
  image.maxval = layout.bitDepth == 16 ? 65535 : 255;
  const bool alpha = layout.channels == 2 || layout.channels == 4;
  const int colours = layout.channels - (alpha ? 1 : 0);
  image.channels = colours;
  image.samples.resize(static_cast<std::size_t>(count));
  if (alpha) image.alpha.resize(static_cast<std::size_t>(count));
  const auto sampleAt = [&](std::size_t byte) -> std::uint32_t {
    return bytesPerChannel == 2 ? (std::uint32_t{raster[byte]} << 8) | raster[byte + 1] : raster[byte];
  };
  const std::size_t pixelBytes = static_cast<std::size_t>(layout.channels * bytesPerChannel);
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
    const std::size_t at = i * pixelBytes;
    std::uint32_t sum = 0;
    for (int c = 0; c < colours; ++c) sum += sampleAt(at + static_cast<std::size_t>(c * bytesPerChannel));
    image.samples[i] = sum;
    if (alpha)
      image.alpha[i] = static_cast<std::uint16_t>(sampleAt(at + static_cast<std::size_t>(colours * bytesPerChannel)));
  }
  return image;
}

GreyImage parseMapImage(std::string_view bytes, std::string_view source) {
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '2' || bytes[1] == '5')) return parsePgm(bytes, source);
  if (isPng(bytes)) return parsePng(bytes, source);
  throw InvalidInput(source, "", "not a PGM (P2, P5) or PNG image");
}

}  // namespace arplace::io

#pragma once
// PNG files written byte by byte (tests/support): the signature, IHDR, optional PLTE and tRNS, one
// zlib-compressed IDAT of filter-0 rows and IEND, each chunk with its CRC. Independent of libpng,
// so that the reader is tested against a writer that does not share its code.
#include <zlib.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace arplace::test {

/// The layout of a PNG file to write.
struct PngSpec {
  std::uint32_t width = 1;
  std::uint32_t height = 1;
  int bitDepth = 8;   ///< 1, 2, 4, 8 or 16
  int colourType = 0; ///< 0 grey, 2 RGB, 3 palette, 4 grey + alpha, 6 RGBA
  std::vector<std::uint8_t> palette;  ///< PLTE: r, g, b per entry (colour type 3)
  std::vector<std::uint8_t> trns;     ///< tRNS chunk data, written when not empty
};

namespace png_detail {

inline void put32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xffu));
}

inline void chunk(std::string& out, const char* type, const std::string& data) {
  put32(out, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out += body;
  put32(out, static_cast<std::uint32_t>(
                 crc32(0, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

}  // namespace png_detail

/// A PNG of `rows` (top row first, each row's bytes packed as the PNG stores them, without the
/// filter byte).
inline std::string pngBytes(const PngSpec& spec, const std::vector<std::string>& rows) {
  using png_detail::chunk;
  using png_detail::put32;
  std::string out("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put32(ihdr, spec.width);
  put32(ihdr, spec.height);
  ihdr += {static_cast<char>(spec.bitDepth), static_cast<char>(spec.colourType), 0, 0, 0};
  chunk(out, "IHDR", ihdr);
  if (!spec.palette.empty()) chunk(out, "PLTE", std::string(spec.palette.begin(), spec.palette.end()));
  if (!spec.trns.empty()) chunk(out, "tRNS", std::string(spec.trns.begin(), spec.trns.end()));
  std::string raw;
  for (const std::string& row : rows) raw += '\0' + row;
  uLongf size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), 6) != Z_OK)
    throw std::runtime_error("zlib failed");
  packed.resize(size);
  chunk(out, "IDAT", packed);
  chunk(out, "IEND", "");
  return out;
}

/// An 8-bit grey PNG of `samples` (top row first).
inline std::string greyPng(std::uint32_t width, const std::vector<int>& samples) {
  PngSpec spec;
  spec.width = width;
  spec.height = static_cast<std::uint32_t>(samples.size() / width);
  std::vector<std::string> rows;
  for (std::uint32_t y = 0; y < spec.height; ++y) {
    std::string row;
    for (std::uint32_t x = 0; x < width; ++x) row.push_back(static_cast<char>(samples[y * width + x]));
    rows.push_back(row);
  }
  return pngBytes(spec, rows);
}

}  // namespace arplace::test

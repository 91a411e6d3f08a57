#pragma once
/// @file gzip.hpp
/// gzip (RFC 1952) compression of whole files in memory, by zlib: the shipped experience datasets
/// are compressed CSV (`*.csv.gz`), read and written by io/experience_store.hpp like plain CSV.

#include <string>
#include <string_view>

namespace arplace::io {

/// True when `path` ends in ".gz" (any letter case).
bool hasGzipSuffix(std::string_view path);

/// gzip stream of `data` at the best compression level. Deterministic: the header carries no file
/// name and a zero modification time, so the same data always gives the same bytes.
std::string gzipCompress(std::string_view data);

/// The data of a gzip stream (several concatenated members are joined, as gunzip does).
/// @throws arplace::InvalidInput(source, "", "not a valid gzip stream: <zlib message>") for a
///         corrupt, truncated or non-gzip input, or one that inflates beyond `maxBytes`
std::string gzipDecompress(std::string_view gz, std::string_view source, std::size_t maxBytes = std::size_t{1} << 32);

}  // namespace arplace::io

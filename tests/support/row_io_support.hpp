// SPDX-License-Identifier: MIT
#pragma once
// Row readers (io/row_io.hpp) against read_image, for the tests of each format: a file read
// through its row reader in bands, bit-for-bit comparison, and the errors of both paths.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "io/row_io.hpp"

namespace hdrtone::test {

// The whole file through its row reader in bands of `band_rows`; nullopt when the format has
// no row reader for this file. `full_bands`: every band but the last has band_rows rows;
// `warnings`: the reader's after the last row.
inline std::optional<Image> read_in_rows(const std::filesystem::path& path, int band_rows,
                                         const ReadOptions& options = {}, bool full_bands = false,
                                         std::vector<std::string>* warnings = nullptr) {
    auto reader = io::open_row_reader(path, options);
    if (!reader) return std::nullopt;
    Image out(reader->width(), reader->height());
    Image band;
    int y = 0;
    for (int n; (n = reader->read_rows(band, band_rows)) > 0; y += n) {
        EXPECT_LE(n, band_rows);
        if (full_bands) {
            EXPECT_EQ(n, std::min(band_rows, out.height() - y)) << path;
        }
        for (int r = 0; r < n; ++r) std::copy(band.row(r).begin(), band.row(r).end(), out.row(y + r).begin());
    }
    EXPECT_EQ(y, out.height()) << path;
    if (warnings) *warnings = reader->warnings();
    return out;
}

inline void expect_same_bits(const Image& whole, const Image& rows, const std::string& what) {
    ASSERT_EQ(whole.width(), rows.width()) << what;
    ASSERT_EQ(whole.height(), rows.height()) << what;
    for (int y = 0; y < whole.height(); ++y) {
        const auto a = whole.row(y), b = rows.row(y);
        for (std::size_t i = 0; i < a.size(); ++i)
            if (std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i])) {
                ADD_FAILURE() << what << ": x " << i / 3 << ", y " << y << ", channel " << i % 3 << ": " << a[i]
                              << " whole, " << b[i] << " in rows";
                return;
            }
    }
}

// The message of read_image (empty when it reads the file) and of the row reader in bands of
// `band_rows` (empty when it reads the file; "none" when it has no row reader for it).
inline std::pair<std::string, std::string> both_errors(const std::filesystem::path& path, int band_rows = 3) {
    std::string whole, rows;
    try {
        read_image(path);
    } catch (const Error& e) {
        whole = e.what();
    }
    try {
        if (!read_in_rows(path, band_rows)) rows = "none";
    } catch (const Error& e) {
        rows = e.what();
    }
    return {whole, rows};
}

}  // namespace hdrtone::test

// SPDX-License-Identifier: MIT
#pragma once
// The one image type of hdrtone: linear float RGB, interleaved, row-major, top row first.

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace hdrtone {

namespace detail {

// std::allocator, except that value-initialisation (vector::resize) leaves floats
// uninitialised: readers and operators that write every value then skip a zero-fill pass.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
    template <typename U>
    struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <typename U>
    DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
    template <typename U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <typename U, typename... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

}  // namespace detail

// What the values of an image are: scene-referred linear light (renderers, HDR files), linear
// display light in [0, 1] (a tone mapper's result before the display's transfer function), or
// display-encoded values ready to be stored (LDR files hold code / max). Writing display-linear
// values to an LDR file is refused: encode them first (hdrtone::to_display in display.hpp).
enum class ImageKind { scene_linear, display_linear, display_encoded };

class Image {
public:
    static constexpr int channels = 3;

    Image() = default;
    // A width x height image with every value 0. Throws std::invalid_argument for negative sizes.
    Image(int width, int height);
    // The same with indeterminate values, for code that writes every value before any is read
    // (readers, per-value maps): it saves a zero-fill pass over the whole image.
    struct Uninitialized {};
    Image(int width, int height, Uninitialized);

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return data_.empty(); }
    std::size_t pixel_count() const { return static_cast<std::size_t>(width_) * height_; }
    std::size_t value_count() const { return data_.size(); }

    // 3 * width floats: R, G, B of pixel 0, then pixel 1, ...
    std::span<float> row(int y) { return {data_.data() + row_offset(y), row_size()}; }
    std::span<const float> row(int y) const { return {data_.data() + row_offset(y), row_size()}; }
    // Every value of the image, rows one after another.
    std::span<float> values() { return data_; }
    std::span<const float> values() const { return data_; }
    // The three channels of pixel (x, y).
    std::span<float, 3> at(int x, int y) {
        return std::span<float, 3>(data_.data() + row_offset(y) + 3 * static_cast<std::size_t>(x), 3);
    }
    std::span<const float, 3> at(int x, int y) const {
        return std::span<const float, 3>(data_.data() + row_offset(y) + 3 * static_cast<std::size_t>(x),
                                         3);
    }

    ImageKind kind() const { return kind_; }
    void set_kind(ImageKind kind) { kind_ = kind; }

    // The same size and values (the kind is not compared).
    friend bool operator==(const Image& a, const Image& b) {
        return a.width_ == b.width_ && a.height_ == b.height_ && a.data_ == b.data_;
    }

private:
    std::size_t row_size() const { return 3 * static_cast<std::size_t>(width_); }
    std::size_t row_offset(int y) const { return static_cast<std::size_t>(y) * row_size(); }

    int width_ = 0;
    int height_ = 0;
    ImageKind kind_ = ImageKind::scene_linear;
    std::vector<float, detail::DefaultInitAllocator<float>> data_;
};

// `image` marked as holding values of `kind` (for returning from operators).
inline Image with_kind(Image image, ImageKind kind) {
    image.set_kind(kind);
    return image;
}

}  // namespace hdrtone

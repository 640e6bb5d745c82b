// Grid<T>: a row-major 2D array with 64-bit indices and a cell spacing in
// world units — the currency of terrain, noise and maps.
//
// Layout: element (x, y) is data()[y * width() + x]; x runs right (columns),
// y runs down (rows), as in an image. cellSpacing() is the distance between
// neighbouring samples in world units (metres by convention); origin() is the
// world position of sample (0, 0), so sample (x, y) sits at
// origin + (x, y) * cellSpacing.
//
// Construction default-initialises elements (no zeroing pass for float), so
// a generator that writes every sample pays for one memory pass, not two.
// Bounds are checked in debug builds (PROC_DCHECK).
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <utility>

#include "proc/core/error.hpp"
#include "proc/core/types.hpp"

namespace proc {

/// A non-owning window into a Grid (or any strided buffer).
template <class T>
class GridView {
 public:
  GridView() = default;
  GridView(T* data, std::int64_t width, std::int64_t height, std::int64_t stride)
      : data_(data), width_(width), height_(height), stride_(stride) {}

  std::int64_t width() const { return width_; }
  std::int64_t height() const { return height_; }
  std::int64_t stride() const { return stride_; }
  T* row(std::int64_t y) const {
    PROC_DCHECK(y >= 0 && y < height_);
    return data_ + y * stride_;
  }
  T& operator()(std::int64_t x, std::int64_t y) const {
    PROC_DCHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
    return data_[y * stride_ + x];
  }

 private:
  T* data_ = nullptr;
  std::int64_t width_ = 0;
  std::int64_t height_ = 0;
  std::int64_t stride_ = 0;
};

template <class T>
class Grid {
 public:
  Grid() = default;
  /// width × height elements, default-initialised. Throws Error(kInput) for
  /// negative sizes. Callers check the memory limit before calling.
  Grid(std::int64_t width, std::int64_t height, double cellSpacing = 1.0)
      : width_(width), height_(height), cellSpacing_(cellSpacing) {
    if (width < 0 || height < 0) throwInput("grid size ", width, "x", height, " is negative");
    if (width * height > 0) data_.reset(new T[static_cast<std::size_t>(width * height)]);
  }
  Grid(std::int64_t width, std::int64_t height, const T& fill, double cellSpacing)
      : Grid(width, height, cellSpacing) {
    std::fill(data(), data() + size(), fill);
  }
  Grid(const Grid& other) : Grid(other.width_, other.height_, other.cellSpacing_) {
    origin_ = other.origin_;
    std::copy(other.data(), other.data() + other.size(), data());
  }
  Grid& operator=(const Grid& other) {
    if (this != &other) *this = Grid(other);
    return *this;
  }
  Grid(Grid&&) noexcept = default;
  Grid& operator=(Grid&&) noexcept = default;

  std::int64_t width() const { return width_; }
  std::int64_t height() const { return height_; }
  std::int64_t size() const { return width_ * height_; }
  bool empty() const { return size() == 0; }
  double cellSpacing() const { return cellSpacing_; }
  void setCellSpacing(double spacing) { cellSpacing_ = spacing; }
  dvec2 origin() const { return origin_; }
  void setOrigin(dvec2 origin) { origin_ = origin; }

  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  T* row(std::int64_t y) {
    PROC_DCHECK(y >= 0 && y < height_);
    return data_.get() + y * width_;
  }
  const T* row(std::int64_t y) const {
    PROC_DCHECK(y >= 0 && y < height_);
    return data_.get() + y * width_;
  }
  T& operator()(std::int64_t x, std::int64_t y) {
    PROC_DCHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
    return data_[y * width_ + x];
  }
  const T& operator()(std::int64_t x, std::int64_t y) const {
    PROC_DCHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
    return data_[y * width_ + x];
  }
  /// Element at (x, y) with coordinates clamped to the grid.
  const T& clamped(std::int64_t x, std::int64_t y) const {
    return (*this)(std::clamp<std::int64_t>(x, 0, width_ - 1), std::clamp<std::int64_t>(y, 0, height_ - 1));
  }

  GridView<T> view() { return GridView<T>(data(), width_, height_, width_); }
  GridView<const T> view() const { return GridView<const T>(data(), width_, height_, width_); }
  /// The w × h window whose top-left sample is (x0, y0); must lie inside.
  GridView<T> window(std::int64_t x0, std::int64_t y0, std::int64_t w, std::int64_t h) {
    PROC_CHECK(x0 >= 0 && y0 >= 0 && w >= 0 && h >= 0 && x0 + w <= width_ && y0 + h <= height_);
    return GridView<T>(data() + y0 * width_ + x0, w, h, width_);
  }
  GridView<const T> window(std::int64_t x0, std::int64_t y0, std::int64_t w, std::int64_t h) const {
    PROC_CHECK(x0 >= 0 && y0 >= 0 && w >= 0 && h >= 0 && x0 + w <= width_ && y0 + h <= height_);
    return GridView<const T>(data() + y0 * width_ + x0, w, h, width_);
  }

 private:
  std::unique_ptr<T[]> data_;
  std::int64_t width_ = 0;
  std::int64_t height_ = 0;
  double cellSpacing_ = 1.0;
  dvec2 origin_{0.0, 0.0};
};

/// Copies a window of `source` into a new tight grid (cell spacing and origin
/// carried over, origin moved to the window's first sample).
template <class T>
Grid<T> crop(const Grid<T>& source, std::int64_t x0, std::int64_t y0, std::int64_t w, std::int64_t h) {
  GridView<const T> v = source.window(x0, y0, w, h);
  Grid<T> out(w, h, source.cellSpacing());
  out.setOrigin(source.origin() + dvec2(double(x0), double(y0)) * source.cellSpacing());
  for (std::int64_t y = 0; y < h; ++y) std::copy(v.row(y), v.row(y) + w, out.row(y));
  return out;
}

}  // namespace proc

// The interface between libproc and its OpenImageIO plugin (libproc_oiio.so).
//
// OpenImageIO pulls in some 260 shared libraries (OpenCV, FFmpeg, …) whose
// relocation costs ~0.4 s at every process start, so libproc does not link
// it: PNG goes through libpng directly, and EXR, TIFF and every other format
// OpenImageIO knows go through this plugin, loaded with dlopen on first use.
// Plain C types only; errors come back as messages.
#pragma once
#include <cstdint>

extern "C" {

/// Writes pixels (float, row-major, interleaved) as `format` ("openexr",
/// "tiff", "png") with pixel type 0 uint8, 1 uint16, 2 half, 3 float.
/// metadata: `count` key/value pairs. Returns null on success, else a message
/// (valid until the next call on this thread).
typedef const char* (*ProcOiioWrite)(const char* path, const char* format, std::int64_t width,
                                     std::int64_t height, int channels, int type, const float* pixels,
                                     const char* colorSpace, const char* const* keys,
                                     const char* const* values, int count,
                                     bool (*progress)(void* opaque, float done), void* opaque);

/// Reads an image: calls allocate(ctx, w, h, channels, storedType) for the
/// float buffer (null return = refuse, e.g. past the memory limit), meta(ctx,
/// key, value) for each string attribute, progress(opaque, done) (if not
/// null) as the pixels are read. Returns null on success or a message.
typedef const char* (*ProcOiioRead)(const char* path, void* ctx,
                                    float* (*allocate)(void* ctx, std::int64_t w, std::int64_t h,
                                                       int channels, int storedType),
                                    void (*meta)(void* ctx, const char* key, const char* value),
                                    bool (*progress)(void* opaque, float done), void* opaque);
}

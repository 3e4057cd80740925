#pragma once

// The interface of trajex's FFmpeg video module (ffmpeg_video.cpp, built as a shared module of
// its own and loaded by ffmpeg_encoder.cpp the first time an MP4 or WebM is written). FFmpeg's
// libraries pull about a hundred more shared libraries into a process (codecs, muxers, network
// and disc libraries); linked into trajex they cost every command, `trajex info` included,
// some 70 ms of CPU and 1,900 page faults at start. Plain C, so that the module and the program
// share no C++ types and no exception crosses between them.

#ifdef __cplusplus
extern "C" {
#endif

#define TRAJEX_FFMPEG_VIDEO_ABI 1

enum TrajexFfmpegFormat { TRAJEX_FFMPEG_MP4 = 0, TRAJEX_FFMPEG_WEBM = 1 };

typedef struct TrajexFfmpegVideo TrajexFfmpegVideo;

// Every function that can fail returns 0 and writes why into `error` (`size` bytes, ended by 0).
typedef struct TrajexFfmpegVideoApi {
  int abi;  // TRAJEX_FFMPEG_VIDEO_ABI
  // 1 when this FFmpeg has the format's encoder and muxer.
  int (*available)(int format, char* error, int size);
  // A video of `format` written to `fd`: a regular file opened for reading and writing (the MP4
  // muxer reads back what it wrote to put its index first), or a character device. Frames are
  // width x height; odd sizes are encoded without their last column or bottom row.
  TrajexFfmpegVideo* (*open)(int fd, int format, int width, int height, double fps, char* error,
                             int size);
  // One frame: 8-bit RGB (components 3) or RGBA (4), rows bottom up as VTK keeps them.
  int (*add)(TrajexFfmpegVideo* video, const unsigned char* pixels, int width, int height,
             int components, char* error, int size);
  // Flushes the encoder and writes the container's end.
  int (*finish)(TrajexFfmpegVideo* video, char* error, int size);
  void (*close)(TrajexFfmpegVideo* video);
} TrajexFfmpegVideoApi;

// The module's one exported symbol.
const TrajexFfmpegVideoApi* trajex_ffmpeg_video_api(void);

#ifdef __cplusplus
}
#endif

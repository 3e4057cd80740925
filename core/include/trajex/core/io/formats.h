#pragma once

// The format registry: which files trajex reads and writes, in two tables. A reader is chosen
// by the file's extension, or by its first bytes when the extension names none; a writer by the
// output's extension and what is written (a take, trajectories, a table, an image, …), so an
// output whose extension names no writer for it is refused before anything is done.
// `trajex info --formats`, the desktop application's file dialogs and batch's folder scan read
// these tables. Adding a format is a row here and its reader or writer in a file of its own.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trajex/core/choices.h"
#include "trajex/core/io/take.h"

namespace trajex::core::io {

inline constexpr double kCmuFrameRate = 120.0;

struct ReadOptions {
  std::string skeletonPath;       // the ASF for an AMC; found beside the AMC when empty
  double amcFps = kCmuFrameRate;  // AMC files store no frame rate
  Decoding decoding = Decoding::Full;
};

struct ReaderRow {
  Format value;
  std::string_view name;
  std::string_view help;
  std::string_view extension;  // lower case, with the dot
  bool (*sniff)(std::string_view head);
  Take (*read)(const std::string& path, const ReadOptions& options);
};

// The readers' entry points for the table (reader.cpp).
Take readBvhTake(const std::string& path, const ReadOptions& options);
Take readAmcTake(const std::string& path, const ReadOptions& options);
bool sniffBvh(std::string_view head);
bool sniffAmc(std::string_view head);

inline constexpr ReaderRow kReaders[] = {
    {Format::Bvh, "bvh", "Biovision Hierarchy: skeleton and motion", ".bvh", sniffBvh, readBvhTake},
    {Format::AsfAmc, "asf/amc", "Acclaim motion with its ASF skeleton (the CMU database)", ".amc",
     sniffAmc, readAmcTake},
};

}  // namespace trajex::core::io

namespace trajex::core {
template <>
struct Choices<io::Format> {
  static constexpr std::string_view what = "take format";
  static std::span<const io::ReaderRow> rows() { return io::kReaders; }
};
}  // namespace trajex::core

namespace trajex::core::io {

// What an output holds; each writer writes one kind.
// JointNames: the names beside a NumPy array of trajectories. Surface: a body's surface over
// time (its vertices on every frame); Mesh: its triangles.
enum class OutputKind {
  Take,
  Trajectories,
  Table,
  Report,
  Scene,
  Image,
  Video,
  JointNames,
  Surface,
  Mesh
};

enum class WriterFormat {
  Bvh,
  PositionsCsv,
  Csv,
  Json,
  SceneJson,
  Png,
  Ogv,
  Glb,
  Gltf,
  PositionsNpy,
  JointNames,
  Mp4,
  Webm,
  PointCache,
  SurfaceNpy,
  Obj
};

struct WriterRow {
  WriterFormat value;
  std::string_view name;
  std::string_view help;
  std::string_view extension;  // lower case, with the dot
  OutputKind kind;
};

inline constexpr WriterRow kWriters[] = {
    {WriterFormat::Bvh, "bvh", "a take: skeleton and motion", ".bvh", OutputKind::Take},
    {WriterFormat::PositionsCsv, "positions-csv",
     "joint trajectories: frame,time,joint,x,y,z (frames 0-based)", ".csv",
     OutputKind::Trajectories},
    {WriterFormat::Csv, "csv", "a table (responses, bone lengths, segments, cues)", ".csv",
     OutputKind::Table},
    {WriterFormat::Json, "json", "a report or segments as JSON", ".json", OutputKind::Report},
    {WriterFormat::SceneJson, "scene", "a scene of several characters (docs/scene.schema.json)",
     ".json", OutputKind::Scene},
    {WriterFormat::Png, "png", "an image", ".png", OutputKind::Image},
    {WriterFormat::Ogv, "ogv", "a video, Ogg Theora", ".ogv", OutputKind::Video},
    {WriterFormat::Glb, "glb",
     "a take or a scene as binary glTF 2.0: skinned figures and one animation, in metres", ".glb",
     OutputKind::Take},
    {WriterFormat::Gltf, "gltf", "a take or a scene as glTF 2.0 JSON, its buffer embedded", ".gltf",
     OutputKind::Take},
    {WriterFormat::PositionsNpy, "positions-npy",
     "joint trajectories as a NumPy array: frames x joints x 3 float64 (NPY 1.0), with "
     "OUT.joints.txt",
     ".npy", OutputKind::Trajectories},
    {WriterFormat::JointNames, "joint-names", "the joint names beside a .npy, one per line", ".txt",
     OutputKind::JointNames},
    {WriterFormat::Mp4, "mp4", "a video, H.264 in MP4 (FFmpeg)", ".mp4", OutputKind::Video},
    {WriterFormat::Webm, "webm", "a video, VP9 in WebM (FFmpeg)", ".webm", OutputKind::Video},
    {WriterFormat::PointCache, "pc2",
     "a body's surface over time as a Point Cache 2 (Blender's Mesh Cache modifier): float32, "
     "metres, Y up",
     ".pc2", OutputKind::Surface},
    {WriterFormat::SurfaceNpy, "surface-npy",
     "a body's surface over time as a NumPy array: frames x vertices x 3 float32, metres", ".npy",
     OutputKind::Surface},
    {WriterFormat::Obj, "obj", "a body's triangles (Wavefront OBJ, metres), its vertices in order",
     ".obj", OutputKind::Mesh},
};

}  // namespace trajex::core::io

namespace trajex::core {
template <>
struct Choices<io::WriterFormat> {
  static constexpr std::string_view what = "output format";
  static std::span<const io::WriterRow> rows() { return io::kWriters; }
};
}  // namespace trajex::core

namespace trajex::core::io {

// The file's extension, lower case, with the dot ("" when it has none).
std::string extensionOf(const std::string& path);

// The reader for a path by its extension alone, or null.
const ReaderRow* readerForExtension(const std::string& path);
// True for a file a reader opens by its extension (batch's folder scan).
bool isTakeFile(const std::string& path);
// "*.bvh *.amc", for file dialogs.
std::string takeFilePatterns();

// The writer for `path` among those of `kind`; an InputError naming `option` and the
// extensions that kind can be written as otherwise.
const WriterRow& writerFor(const std::string& path, OutputKind kind, const std::string& option);
// The extensions `kind` is written as: ".bvh" or ".csv or .json".
std::string extensionsOf(OutputKind kind);

}  // namespace trajex::core::io

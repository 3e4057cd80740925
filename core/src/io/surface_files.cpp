#include "trajex/core/io/surface_files.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/io/positions_npy.h"

namespace trajex::core::io {

static_assert(std::endian::native == std::endian::little,
              "Point Cache and NPY float32 data are written as the machine holds them");

namespace {

template <class T>
void put(std::ostream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof value);
}

// The vertices, frame after frame, as float32 x, y, z, a block of frames at a time from one
// small buffer.
void putVertices(std::ostream& out, const SurfaceSequence& surface, double scale) {
  const auto s = static_cast<float>(scale);
  std::vector<float> buffer;
  for (int f = 0; f < surface.frameCount && out; ++f) {
    buffer.clear();
    for (const Eigen::Vector3f& p : surface.frame(f))
      for (int k = 0; k < 3; ++k) buffer.push_back(s * p[k]);
    out.write(reinterpret_cast<const char*>(buffer.data()),
              static_cast<std::streamsize>(buffer.size() * sizeof(float)));
  }
}

}  // namespace

void writeSurface(const std::string& path, const SurfaceSequence& surface, double scale,
                  int firstFrame) {
  const WriterFormat format = writerFor(path, OutputKind::Surface, path).value;
  AtomicFile file(path);
  std::ostream& out = file.stream();
  if (format == WriterFormat::PointCache) {
    const char signature[12] = "POINTCACHE2";  // and its terminating zero
    out.write(signature, sizeof signature);
    put<std::int32_t>(out, 1);
    put<std::int32_t>(out, surface.vertexCount);
    put<float>(out, static_cast<float>(firstFrame));
    put<float>(out, 1.0f);
    put<std::int32_t>(out, surface.frameCount);
  } else {
    const std::string header = npyHeader({surface.frameCount, surface.vertexCount, 3}, "<f4");
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
  }
  putVertices(out, surface, scale);
  file.commit();
}

void writeSurfaceMesh(const std::string& path, std::span<const std::array<int, 3>> triangles,
                      const SurfaceSequence& surface, int frame, double scale) {
  writerFor(path, OutputKind::Mesh, path);
  std::ostringstream text;
  text.imbue(std::locale::classic());
  text << "# trajex body: " << surface.vertexCount << " vertices, " << triangles.size()
       << " triangles, metres, Y up\n";
  text.precision(7);
  for (const Eigen::Vector3f& p : surface.frame(frame))
    text << "v " << scale * p.x() << ' ' << scale * p.y() << ' ' << scale * p.z() << '\n';
  for (const auto& t : triangles)
    text << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  writeFileAtomically(path, text.str());
}

}  // namespace trajex::core::io

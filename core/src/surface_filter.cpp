#include "trajex/core/surface_filter.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "trajex/core/limits.h"

namespace trajex::core {

namespace {

// Vertices filtered together: 64 vertices (192 channels) of a 4,579-frame take are 7 MB of
// doubles, enough work per task and few enough tasks to share among the cores.
constexpr int kChunkVertices = 64;
// Frames moved between the frame-major sequence and a chunk's channels at a time.
constexpr int kTransposeFrames = 64;

// The volume is restored to this share of itself, in at most this many Newton steps.
constexpr double kVolumeTolerance = 1e-7;
constexpr int kVolumeSteps = 20;

Eigen::Vector3d corner(std::span<const Eigen::Vector3f> v, int i) {
  return v[i].cast<double>();
}

// Moves `vertices` along their normals so that they enclose `target`. With every vertex p at
// p + δ·n, the enclosed volume Σ a·(b×c)/6 is a cubic in δ whose coefficients one pass over the
// triangles gives; Newton's method solves it from δ = ΔV / V'(0) (V'(0) is about the area).
struct VolumeKept {
  double before = 0;  // the volume the vertices enclosed
  double offset = 0;  // how far they were moved along their normals
};
VolumeKept keepVolume(std::span<const std::array<int, 3>> triangles,
                      std::span<Eigen::Vector3f> vertices, double target) {
  if (vertices.empty()) return {};
  std::vector<Eigen::Vector3f> unit(vertices.size());
  surfaceNormals(triangles, vertices, unit);
  std::vector<Eigen::Vector3d> normals(unit.size());
  for (std::size_t k = 0; k < unit.size(); ++k) normals[k] = unit[k].cast<double>();
  const Eigen::Vector3d o = corner(vertices, 0);
  double v[4] = {0, 0, 0, 0};  // V(δ) = v0 + v1 δ + v2 δ² + v3 δ³, times 6
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = corner(vertices, t[0]) - o, b = corner(vertices, t[1]) - o,
                          c = corner(vertices, t[2]) - o;
    const Eigen::Vector3d &na = normals[t[0]], &nb = normals[t[1]], &nc = normals[t[2]];
    v[0] += a.dot(b.cross(c));
    v[1] += na.dot(b.cross(c)) + a.dot(nb.cross(c)) + a.dot(b.cross(nc));
    v[2] += na.dot(nb.cross(c)) + na.dot(b.cross(nc)) + a.dot(nb.cross(nc));
    v[3] += na.dot(nb.cross(nc));
  }
  const double goal = 6 * target;
  auto miss = [&](double d) { return v[0] + d * (v[1] + d * (v[2] + d * v[3])) - goal; };
  auto slope = [&](double d) { return v[1] + d * (2 * v[2] + d * 3 * v[3]); };
  if (!(v[1] > 0) || std::abs(miss(0)) <= kVolumeTolerance * std::abs(goal)) return {v[0] / 6, 0};
  double d = -miss(0) / v[1];
  for (int step = 0; step < kVolumeSteps && std::abs(miss(d)) > kVolumeTolerance * std::abs(goal);
       ++step) {
    const double s = slope(d);
    if (!(s > 0)) break;
    d -= miss(d) / s;
  }
  for (std::size_t k = 0; k < vertices.size(); ++k)
    vertices[k] = (vertices[k].cast<double>() + d * normals[k]).cast<float>();
  return {v[0] / 6, d};
}

// One frame's volumes (the reference's and the frame's) and flipped triangles, from one cross
// product per triangle and surface: a·(b×c) about a point o is (a−o)·((b−a)×(c−a)).
struct FrameCheck {
  double referenceVolume = 0, volume = 0;
  int flipped = 0;
};
FrameCheck checkFrame(std::span<const std::array<int, 3>> triangles,
                      std::span<const Eigen::Vector3f> reference,
                      std::span<const Eigen::Vector3f> now) {
  FrameCheck c;
  if (reference.empty()) return c;
  const Eigen::Vector3d o = corner(reference, 0), p = corner(now, 0);
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = corner(reference, t[0]);
    const Eigen::Vector3d r = (corner(reference, t[1]) - a).cross(corner(reference, t[2]) - a);
    const Eigen::Vector3d b = corner(now, t[0]);
    const Eigen::Vector3d n = (corner(now, t[1]) - b).cross(corner(now, t[2]) - b);
    c.referenceVolume += (a - o).dot(r);
    c.volume += (b - p).dot(n);
    if (r.squaredNorm() != 0 && !(n.dot(r) > 0)) ++c.flipped;
  }
  c.referenceVolume /= 6;
  c.volume /= 6;
  return c;
}

}  // namespace

double surfaceFilterBytes(int vertices, int frames) {
  const double sequence = static_cast<double>(vertices) * frames * sizeof(Eigen::Vector3f);
  // A chunk's trajectories, the filtered ones and the filter's response: three in doubles.
  const double chunk = 3.0 * 3 * kChunkVertices * frames * sizeof(double);
  return 2 * sequence + tbb::this_task_arena::max_concurrency() * chunk;
}

SurfaceSequence skinSequence(const BodyMesh& body, const Trajectories& positions, Skinning skinning,
                             double scale) {
  if (positions.jointCount() != static_cast<int>(body.parents.size()))
    throw std::logic_error("skinSequence: the trajectories are not of the body's skeleton");
  SurfaceSequence out;
  out.frameCount = positions.frameCount();
  out.vertexCount = body.vertexCount();
  out.positions.resize(static_cast<std::size_t>(out.frameCount) * out.vertexCount);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, out.frameCount, 16), [&](const tbb::blocked_range<int>& frames) {
        for (int f = frames.begin(); f != frames.end(); ++f) {
          const std::vector<JointPose> poses = posesFromPositions(body, positions, f, scale);
          const std::span<Eigen::Vector3f> frame = out.frame(f);
          skin(body, poses, skinning, frame, {});
        }
      });
  return out;
}

int flippedTriangles(std::span<const std::array<int, 3>> triangles,
                     std::span<const Eigen::Vector3f> reference,
                     std::span<const Eigen::Vector3f> now) {
  return checkFrame(triangles, reference, now).flipped;
}

void surfaceNormals(std::span<const std::array<int, 3>> triangles,
                    std::span<const Eigen::Vector3f> vertices, std::span<Eigen::Vector3f> normals) {
  std::fill(normals.begin(), normals.end(), Eigen::Vector3f::Zero());
  for (const auto& t : triangles) {
    const Eigen::Vector3f n =
        (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    for (const int v : t) normals[v] += n;
  }
  for (Eigen::Vector3f& n : normals) {
    const float length = n.norm();
    if (length > 0) n /= length;
  }
}

double enclosedVolume(std::span<const std::array<int, 3>> triangles,
                      std::span<const Eigen::Vector3f> vertices) {
  if (vertices.empty()) return 0;
  // About the first vertex, so that a body far from the origin loses no digits.
  const Eigen::Vector3d o = corner(vertices, 0);
  double sixTimes = 0;
  for (const auto& t : triangles)
    sixTimes += (corner(vertices, t[0]) - o)
                    .dot((corner(vertices, t[1]) - o).cross(corner(vertices, t[2]) - o));
  return sixTimes / 6;
}

double SurfaceFilterReport::maxFilteredVolumeChange() const {
  double m = 0;
  for (std::size_t f = 0; f < skinnedVolume.size(); ++f)
    m = std::max(m, std::abs(filteredVolume[f] / skinnedVolume[f] - 1));
  return m;
}

double SurfaceFilterReport::maxVolumeChange() const {
  double m = 0;
  for (std::size_t f = 0; f < skinnedVolume.size(); ++f)
    m = std::max(m, std::abs(volume[f] / skinnedVolume[f] - 1));
  return m;
}

long long SurfaceFilterReport::flippedTriangleFrames() const {
  long long n = 0;
  for (const int f : flipped) n += f;
  return n;
}

int SurfaceFilterReport::framesWithFlips() const {
  return static_cast<int>(std::count_if(flipped.begin(), flipped.end(), [](int f) { return f; }));
}

SurfaceSequence filterSurface(const BodyMesh& body, const SurfaceSequence& skinned,
                              const SurfaceFilterOptions& options, SurfaceFilterReport* report) {
  if (skinned.vertexCount != body.vertexCount())
    throw std::logic_error("filterSurface: the sequence is not of the body's surface");
  const int frames = skinned.frameCount;
  const int vertices = skinned.vertexCount;
  // Refuse a filter the take is too short for before any chunk is started.
  checkFilterWidth(options.params.sigma, options.params.fps, frames);
  SurfaceSequence out;
  out.frameCount = frames;
  out.vertexCount = vertices;
  out.positions.resize(skinned.positions.size());
  const int chunks = (vertices + kChunkVertices - 1) / kChunkVertices;
  tbb::parallel_for(0, chunks, [&](int chunk) {
    const int first = chunk * kChunkVertices;
    const int count = std::min(kChunkVertices, vertices - first);
    // Frame rows to channel columns a block of frames at a time, so that both the rows read
    // and the columns written stay in cache.
    Trajectories part = Trajectories::uninitialized(count, frames);
    Eigen::MatrixXd& in = part.data();
    for (int f0 = 0; f0 < frames; f0 += kTransposeFrames) {
      const int f1 = std::min(frames, f0 + kTransposeFrames);
      for (int v = 0; v < count; ++v)
        for (int f = f0; f < f1; ++f) {
          const Eigen::Vector3f& p = skinned.frame(f)[first + v];
          in(f, 3 * v) = p.x();
          in(f, 3 * v + 1) = p.y();
          in(f, 3 * v + 2) = p.z();
        }
    }
    const Trajectories filtered = filterTrajectories(part, options.mode, options.params);
    const Eigen::MatrixXd& result = filtered.data();
    for (int f0 = 0; f0 < frames; f0 += kTransposeFrames) {
      const int f1 = std::min(frames, f0 + kTransposeFrames);
      for (int v = 0; v < count; ++v)
        for (int f = f0; f < f1; ++f)
          out.frame(f)[first + v] = Eigen::Vector3f(static_cast<float>(result(f, 3 * v)),
                                                    static_cast<float>(result(f, 3 * v + 1)),
                                                    static_cast<float>(result(f, 3 * v + 2)));
    }
  });
  SurfaceFilterReport r;
  r.skinnedVolume.resize(frames);
  r.filteredVolume.resize(frames);
  r.volume.resize(frames);
  r.offset.assign(frames, 0);
  r.flipped.resize(frames);
  tbb::parallel_for(0, frames, [&](int f) {
    if (options.keepVolume) {
      const VolumeKept kept = keepVolume(body.triangles, out.frame(f),
                                         enclosedVolume(body.triangles, skinned.frame(f)));
      r.filteredVolume[f] = kept.before;
      r.offset[f] = kept.offset;
    }
    const FrameCheck check = checkFrame(body.triangles, skinned.frame(f), out.frame(f));
    r.skinnedVolume[f] = check.referenceVolume;
    if (!options.keepVolume) r.filteredVolume[f] = check.volume;
    r.volume[f] = check.volume;
    r.flipped[f] = check.flipped;
  });
  if (report) *report = std::move(r);
  return out;
}

SurfaceSequence exaggerateBodySurface(const BodyMesh& body, const Trajectories& positions,
                                      const SurfaceFilterOptions& options, Skinning skinning,
                                      double scale, SurfaceFilterReport* report) {
  const int frames = positions.frameCount();
  std::ostringstream what;
  what << "the body's surface (" << body.vertexCount() << " vertices) over " << frames << " frames";
  checkMemory(surfaceFilterBytes(body.vertexCount(), frames), what.str());
  return filterSurface(body, skinSequence(body, positions, skinning, scale), options, report);
}

}  // namespace trajex::core

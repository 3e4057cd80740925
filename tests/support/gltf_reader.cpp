#include "gltf_reader.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

namespace trajex::test {

namespace {
tinygltf::Model load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) throw std::runtime_error(path + ": cannot read");
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = bytes.compare(0, 4, "glTF") == 0;
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                           reinterpret_cast<const unsigned char*>(bytes.data()),
                                           static_cast<unsigned>(bytes.size()))
             : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(),
                                          static_cast<unsigned>(bytes.size()), "");
  if (!ok || !err.empty() || !warn.empty())
    throw std::runtime_error(path + ": tinygltf: " + err + warn);
  return model;
}
}  // namespace

int components(const tinygltf::Model& model, int accessor) {
  switch (model.accessors.at(accessor).type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT4:
      return 16;
  }
  throw std::runtime_error("accessor type not read by the test reader");
}

std::vector<double> accessorValues(const tinygltf::Model& model, int index) {
  const tinygltf::Accessor& a = model.accessors.at(index);
  const tinygltf::BufferView& view = model.bufferViews.at(a.bufferView);
  const std::vector<unsigned char>& data = model.buffers.at(view.buffer).data;
  const int n = components(model, index);
  std::size_t size = 0;
  switch (a.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      size = 4;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      size = 2;
      break;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      size = 1;
      break;
    default:
      throw std::runtime_error("component type not read by the test reader");
  }
  const std::size_t stride = view.byteStride ? view.byteStride : n * size;
  const std::size_t start = view.byteOffset + a.byteOffset;
  if (a.count > 0 && start + (a.count - 1) * stride + n * size > view.byteOffset + view.byteLength)
    throw std::runtime_error("accessor runs past its buffer view");
  if (view.byteOffset + view.byteLength > data.size())
    throw std::runtime_error("buffer view runs past its buffer");
  std::vector<double> out;
  out.reserve(a.count * n);
  for (std::size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < n; ++c) {
      const unsigned char* p = data.data() + start + i * stride + c * size;
      if (size == 4) {
        float f;
        std::memcpy(&f, p, 4);
        out.push_back(f);
      } else if (size == 2) {
        std::uint16_t u;
        std::memcpy(&u, p, 2);
        out.push_back(u);
      } else {
        out.push_back(*p);
      }
    }
  return out;
}

namespace {

std::map<std::pair<int, std::string>, GltfTrack> tracks(const tinygltf::Model& model) {
  std::map<std::pair<int, std::string>, GltfTrack> out;
  if (model.animations.empty()) return out;
  const tinygltf::Animation& a = model.animations[0];
  for (const tinygltf::AnimationChannel& c : a.channels) {
    const tinygltf::AnimationSampler& s = a.samplers.at(c.sampler);
    GltfTrack t;
    t.times = accessorValues(model, s.input);
    t.values = accessorValues(model, s.output);
    t.step = s.interpolation == "STEP";
    out[{c.target_node, c.target_path}] = std::move(t);
  }
  return out;
}

// Key k and the fraction towards key k + 1 at time t.
std::pair<std::size_t, double> locate(const std::vector<double>& times, double t) {
  if (t <= times.front()) return {0, 0.0};
  if (t >= times.back()) return {times.size() - 1, 0.0};
  const auto after = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t k = static_cast<std::size_t>(after - times.begin()) - 1;
  return {k, (t - times[k]) / (times[k + 1] - times[k])};
}

std::vector<GltfFigure> findFigures(
    const tinygltf::Model& model, const std::map<std::pair<int, std::string>, GltfTrack>& animated);

}  // namespace

GltfFile::GltfFile(const std::string& path)
    : model_(load(path)), tracks_(tracks(model_)), figures_(findFigures(model_, tracks_)) {}

std::vector<Eigen::Matrix4d> GltfFile::worldTransforms(double t) const {
  const tinygltf::Model& model = model_;
  const auto& animated = tracks_;
  const int n = static_cast<int>(model.nodes.size());
  std::vector<Eigen::Matrix4d> local(n, Eigen::Matrix4d::Identity());
  for (int i = 0; i < n; ++i) {
    const tinygltf::Node& node = model.nodes[i];
    if (!node.matrix.empty()) {
      local[i] = Eigen::Map<const Eigen::Matrix4d>(node.matrix.data());
      continue;
    }
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    if (!node.translation.empty())
      translation = {node.translation[0], node.translation[1], node.translation[2]};
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    if (!node.rotation.empty())
      rotation = Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1],
                                    node.rotation[2]);
    Eigen::Vector3d scale = Eigen::Vector3d::Ones();
    if (!node.scale.empty()) scale = {node.scale[0], node.scale[1], node.scale[2]};
    if (auto it = animated.find({i, "translation"}); it != animated.end()) {
      const GltfTrack& tr = it->second;
      const auto [k, alpha] = locate(tr.times, t);
      const Eigen::Vector3d a(tr.values[3 * k], tr.values[3 * k + 1], tr.values[3 * k + 2]);
      if (alpha == 0 || tr.step) {
        translation = a;
      } else {
        const Eigen::Vector3d b(tr.values[3 * k + 3], tr.values[3 * k + 4], tr.values[3 * k + 5]);
        translation = (1 - alpha) * a + alpha * b;
      }
    }
    if (auto it = animated.find({i, "rotation"}); it != animated.end()) {
      const GltfTrack& tr = it->second;
      const auto [k, alpha] = locate(tr.times, t);
      const double* v = tr.values.data() + 4 * k;
      const Eigen::Quaterniond a(v[3], v[0], v[1], v[2]);
      if (alpha == 0 || tr.step) {
        rotation = a;
      } else {
        const Eigen::Quaterniond b(v[7], v[4], v[5], v[6]);
        rotation = a.slerp(alpha, b);
      }
    }
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation.normalized().toRotationMatrix() * scale.asDiagonal();
    m.topRightCorner<3, 1>() = translation;
    local[i] = m;
  }
  // Parents first: walk down from the scene's roots.
  std::vector<Eigen::Matrix4d> world(n, Eigen::Matrix4d::Identity());
  std::vector<std::pair<int, Eigen::Matrix4d>> stack;
  for (int root : model.scenes.at(model.defaultScene < 0 ? 0 : model.defaultScene).nodes)
    stack.emplace_back(root, Eigen::Matrix4d::Identity());
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    world[node] = parent * local[node];
    for (int child : model.nodes[node].children) stack.emplace_back(child, world[node]);
  }
  return world;
}

namespace {
std::vector<GltfFigure> findFigures(
    const tinygltf::Model& model,
    const std::map<std::pair<int, std::string>, GltfTrack>& animated) {
  std::vector<GltfFigure> out;
  const tinygltf::Scene& scene = model.scenes.at(model.defaultScene < 0 ? 0 : model.defaultScene);
  for (int root : scene.nodes) {
    const tinygltf::Node& node = model.nodes[root];
    if (node.children.empty()) continue;
    GltfFigure f;
    f.name = node.name;
    f.node = root;
    // Depth first, children in order (the order a BVH file lists them).
    std::vector<int> stack(node.children.rbegin(), node.children.rend());
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      f.joints.push_back(j);
      const auto& children = model.nodes[j].children;
      stack.insert(stack.end(), children.rbegin(), children.rend());
      for (const char* path : {"rotation", "translation"})
        if (auto it = animated.find({j, path}); it != animated.end() && f.keyTimes.empty())
          f.keyTimes = it->second.times;
    }
    for (int s : scene.nodes)
      if (model.nodes[s].skin >= 0 &&
          std::find(f.joints.begin(), f.joints.end(),
                    model.skins[model.nodes[s].skin].joints.at(0)) != f.joints.end()) {
        f.meshNode = s;
        f.skin = model.nodes[s].skin;
      }
    out.push_back(std::move(f));
  }
  return out;
}
}  // namespace

std::vector<SkinnedVertex> GltfFile::skinnedVertices(
    const GltfFigure& figure, const std::vector<Eigen::Matrix4d>& world) const {
  const tinygltf::Model& model = model_;
  std::vector<SkinnedVertex> out;
  if (figure.meshNode < 0) return out;
  const tinygltf::Skin& skin = model.skins.at(figure.skin);
  const std::vector<double> ibm = accessorValues(model, skin.inverseBindMatrices);
  std::vector<Eigen::Matrix4d> jointMatrix(skin.joints.size());
  for (std::size_t i = 0; i < skin.joints.size(); ++i) {
    Eigen::Matrix4d inverseBind;
    for (int k = 0; k < 16; ++k) inverseBind.data()[k] = ibm[16 * i + k];  // column-major
    jointMatrix[i] = world[skin.joints[i]] * inverseBind;
  }
  const tinygltf::Mesh& mesh = model.meshes.at(model.nodes[figure.meshNode].mesh);
  for (const tinygltf::Primitive& p : mesh.primitives) {
    const std::vector<double> position = accessorValues(model, p.attributes.at("POSITION"));
    const std::vector<double> joints = accessorValues(model, p.attributes.at("JOINTS_0"));
    const std::vector<double> weights = accessorValues(model, p.attributes.at("WEIGHTS_0"));
    for (std::size_t v = 0; v < position.size() / 3; ++v) {
      SkinnedVertex s;
      s.bind = {position[3 * v], position[3 * v + 1], position[3 * v + 2]};
      Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
      for (int k = 0; k < 4; ++k) {
        const double w = weights[4 * v + k];
        const int j = static_cast<int>(joints[4 * v + k]);
        s.weightSum += w;
        if (w > s.weight) {
          s.weight = w;
          s.joint = j;
        }
        if (w != 0) m += w * jointMatrix.at(j);
      }
      s.skinned = (m * s.bind.homogeneous()).head<3>();
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace trajex::test

#include "trajex/scene/scene.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/text_file.h"
#include "trajex/core/limits.h"
#include "trajex/core/log_kernel.h"
#include "trajex/core/rotation.h"
#include "trajex/scene/json_text.h"

namespace trajex::scene {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw core::InputError(path_, 0, where + ": " + what);
  }

  void onlyKeys(const json& j, const std::string& where, std::set<std::string> allowed) const {
    for (const auto& [key, value] : j.items())
      if (!allowed.count(key)) fail(where + "/" + key, "unknown field");
  }

  std::string string(const json& j, const std::string& key, const std::string& where,
                     bool required) const {
    if (!j.contains(key)) {
      if (required) fail(where + "/" + key, "missing (expected a string)");
      return "";
    }
    if (!j[key].is_string() || j[key].get<std::string>().empty())
      fail(where + "/" + key, "expected a non-empty string");
    return j[key].get<std::string>();
  }

  double number(const json& j, const std::string& key, const std::string& where, double fallback,
                double lo, double hi) const {
    if (!j.contains(key)) return fallback;
    if (!j[key].is_number()) fail(where + "/" + key, "expected a number");
    const double v = j[key].get<double>();
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(where + "/" + key, "expected a number from " + format(lo) + " to " + format(hi));
    return v;
  }

  template <class E>
  E choice(const json& j, const std::string& key, const std::string& where) const {
    const std::string name = string(j, key, where, true);
    if (const auto* row = core::findChoice<E>(name)) return row->value;
    fail(where + "/" + key, "expected " + core::choiceList<E>());
  }

  static std::string format(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  std::string resolve(const std::string& file) const {
    const fs::path p(file);
    return p.is_absolute() ? file : (fs::path(path_).parent_path() / p).string();
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Two whole frame numbers a frame index can hold (get<int> of a larger JSON integer wraps).
bool frameNumbers(const json& f) {
  if (!f.is_array() || f.size() != 2) return false;
  for (const json& v : f)
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > core::kMaxFrames)
      return false;
  return true;
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& path) {
  Reader r(path);
  json j = parseJsonText(text, path);
  if (!j.is_object()) r.fail("", "expected an object with \"characters\"");
  r.onlyKeys(j, "", {"characters", "contacts", "$schema", "description"});
  if (!j.contains("characters") || !j["characters"].is_array() || j["characters"].empty())
    r.fail("/characters", "expected a non-empty array of characters");
  Scene scene;
  scene.path = path;
  std::set<std::string> names;
  for (std::size_t i = 0; i < j["characters"].size(); ++i) {
    const json& c = j["characters"][i];
    const std::string where = "/characters/" + std::to_string(i);
    if (!c.is_object()) r.fail(where, "expected an object");
    r.onlyKeys(c, where,
               {"name", "file", "skeleton", "fps", "offset", "heading_deg", "time_offset_s",
                "retarget", "exaggerate"});
    CharacterSpec spec;
    spec.file = r.resolve(r.string(c, "file", where, true));
    const std::string skeleton = r.string(c, "skeleton", where, false);
    if (!skeleton.empty()) spec.skeleton = r.resolve(skeleton);
    spec.name =
        c.contains("name") ? r.string(c, "name", where, true) : "character" + std::to_string(i + 1);
    if (!names.insert(spec.name).second)
      r.fail(where + "/name", "name '" + spec.name + "' is used twice");
    spec.fps = r.number(c, "fps", where, 120, 1e-3, 1e5);
    if (c.contains("offset")) {
      const json& o = c["offset"];
      if (!o.is_array() || o.size() != 3 || !o[0].is_number() || !o[1].is_number() ||
          !o[2].is_number())
        r.fail(where + "/offset", "expected three numbers [x, y, z]");
      for (int k = 0; k < 3; ++k) spec.offset[k] = o[k].get<double>();
    }
    spec.headingDeg = r.number(c, "heading_deg", where, 0, -3600, 3600);
    spec.timeOffsetS = r.number(c, "time_offset_s", where, 0, -3600, 3600);
    if (c.contains("retarget")) {
      const json& t = c["retarget"];
      const std::string w = where + "/retarget";
      if (!t.is_object()) r.fail(w, "expected an object");
      r.onlyKeys(t, w, {"to", "age", "height", "method", "velocity_ratio"});
      RetargetSpec rs;
      rs.to = r.string(t, "to", w, true);
      if (rs.to != "child") r.fail(w + "/to", "only \"child\" is supported");
      rs.age = r.number(t, "age", w, 0, 2, 99);
      rs.height = r.number(t, "height", w, 0, 0.865, 1.768);
      if ((rs.age > 0) == (rs.height > 0)) r.fail(w, "give exactly one of \"age\" and \"height\"");
      if (t.contains("method")) rs.method = r.choice<core::RetargetMethod>(t, "method", w);
      rs.velocityRatio = r.number(t, "velocity_ratio", w, 0, 1e-3, 10);
      spec.retarget = rs;
    }
    if (c.contains("exaggerate")) {
      const json& e = c["exaggerate"];
      const std::string w = where + "/exaggerate";
      if (!e.is_object()) r.fail(w, "expected an object");
      r.onlyKeys(e, w,
                 {"amount", "sigma", "mode", "keep_feet", "stretch", "joints", "frames", "targets",
                  "sigma_range"});
      ExaggerateSpec es;
      es.amount = r.number(e, "amount", w, 0, 0, 100);
      if (e.contains("sigma")) es.sigma = r.string(e, "sigma", w, true);
      try {
        (void)core::Sigma::parse(es.sigma);
      } catch (const core::InputError& ex) {
        r.fail(w + "/sigma", ex.message());
      }
      if (e.contains("mode")) es.mode = r.choice<core::FilterMode>(e, "mode", w);

      if (e.contains("keep_feet")) {
        if (!e["keep_feet"].is_boolean()) r.fail(w + "/keep_feet", "expected true or false");
        es.keepFeet = e["keep_feet"].get<bool>();
      }
      es.stretch = r.number(e, "stretch", w, 0, 1e-6, 1e6);
      if (e.contains("joints")) {
        if (!e["joints"].is_array()) r.fail(w + "/joints", "expected an array of joint names");
        for (const json& name : e["joints"]) {
          if (!name.is_string()) r.fail(w + "/joints", "expected joint names");
          es.joints.push_back(name.get<std::string>());
        }
      }
      if (e.contains("frames")) {
        const json& f = e["frames"];
        if (!frameNumbers(f) || f[1].get<int>() <= f[0].get<int>())
          r.fail(w + "/frames", "expected [first, last] whole frames, 0 <= first < last");
        es.first = f[0].get<int>();
        es.last = f[1].get<int>();
      }
      if (e.contains("targets")) {
        const json& t = e["targets"];
        if (!t.is_object()) r.fail(w + "/targets", "expected {\"JOINT\": [x, y, z], ...}");
        for (const auto& [name, point] : t.items()) {
          if (!point.is_array() || point.size() != 3 || !point[0].is_number() ||
              !point[1].is_number() || !point[2].is_number())
            r.fail(w + "/targets/" + name, "expected three numbers [x, y, z]");
          es.targets.push_back(
              {name, {point[0].get<double>(), point[1].get<double>(), point[2].get<double>()}});
        }
      }
      if (e.contains("sigma_range")) {
        const json& g = e["sigma_range"];
        if (!g.is_array() || g.size() != 2 || !g[0].is_string() || !g[1].is_string())
          r.fail(w + "/sigma_range", "expected two widths, e.g. [\"0.4f\", \"1.0f\"]");
        es.sigma1 = g[0].get<std::string>();
        es.sigma2 = g[1].get<std::string>();
        core::SigmaUnit units[2];
        try {
          units[0] = core::Sigma::parse(es.sigma1).unit;
          units[1] = core::Sigma::parse(es.sigma2).unit;
        } catch (const core::InputError& ex) {
          r.fail(w + "/sigma_range", ex.message());
        }
        if (units[0] != units[1]) r.fail(w + "/sigma_range", "give both widths in the same unit");
      }
      if (es.stretch > 0 && !es.targets.empty())
        r.fail(w, "give \"stretch\" or \"targets\", not both");
      if (es.stretch > 0 && es.joints.empty()) r.fail(w + "/joints", "name the joints to stretch");
      spec.exaggerate = es;
    }
    scene.characters.push_back(std::move(spec));
  }
  if (j.contains("contacts")) {
    if (!j["contacts"].is_array()) r.fail("/contacts", "expected an array of contacts");
    for (std::size_t i = 0; i < j["contacts"].size(); ++i) {
      const json& c = j["contacts"][i];
      const std::string where = "/contacts/" + std::to_string(i);
      if (!c.is_object()) r.fail(where, "expected an object");
      r.onlyKeys(c, where, {"a", "joint_a", "b", "joint_b", "frames", "weight", "blend_s"});
      ContactSpec spec;
      spec.a = r.string(c, "a", where, true);
      spec.jointA = r.string(c, "joint_a", where, true);
      spec.b = r.string(c, "b", where, true);
      spec.jointB = r.string(c, "joint_b", where, true);
      for (const std::string* name : {&spec.a, &spec.b})
        if (!names.count(*name)) r.fail(where, "no character is named '" + *name + "'");
      if (spec.a == spec.b) r.fail(where, "a contact ties two different characters");
      if (c.contains("frames")) {
        const json& f = c["frames"];
        if (!frameNumbers(f) || f[1].get<int>() < f[0].get<int>())
          r.fail(where + "/frames", "expected [first, last] whole frames, 0 <= first <= last");
        spec.first = f[0].get<int>();
        spec.last = f[1].get<int>();
      }
      spec.weight = r.number(c, "weight", where, 200, 1e-3, 1e6);
      spec.blendS = r.number(c, "blend_s", where, 0.25, 0, 60);
      scene.contacts.push_back(spec);
    }
  }
  return scene;
}

Eigen::Isometry3d placement(const CharacterSpec& spec) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(spec.offset[0], spec.offset[1], spec.offset[2]));
  t.rotate(Eigen::AngleAxisd(core::degToRad(spec.headingDeg), Eigen::Vector3d::UnitY()));
  return t;
}

std::string formatScene(const Scene& scene, const std::string& path) {
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  auto relative = [&](const std::string& file) {
    if (file.empty()) return file;
    const fs::path r = fs::absolute(file).lexically_normal().lexically_relative(base);
    return r.empty() || *r.begin() == ".." ? fs::absolute(file).lexically_normal().string()
                                           : r.generic_string();
  };
  json characters = json::array();
  for (const CharacterSpec& c : scene.characters) {
    json j = {{"name", c.name}, {"file", relative(c.file)}};
    if (!c.skeleton.empty()) j["skeleton"] = relative(c.skeleton);
    if (c.fps != 120) j["fps"] = c.fps;
    if (c.offset != std::array<double, 3>{0, 0, 0}) j["offset"] = c.offset;
    if (c.headingDeg != 0) j["heading_deg"] = c.headingDeg;
    if (c.timeOffsetS != 0) j["time_offset_s"] = c.timeOffsetS;
    if (c.retarget) {
      json r = {{"to", c.retarget->to}, {"method", core::choiceName(c.retarget->method)}};
      if (c.retarget->age > 0) r["age"] = c.retarget->age;
      if (c.retarget->height > 0) r["height"] = c.retarget->height;
      if (c.retarget->velocityRatio > 0) r["velocity_ratio"] = c.retarget->velocityRatio;
      j["retarget"] = r;
    }
    if (c.exaggerate) {
      json e = {{"sigma", c.exaggerate->sigma},
                {"mode", core::choiceName(c.exaggerate->mode)},
                {"keep_feet", c.exaggerate->keepFeet}};
      if (c.exaggerate->amount > 0) e["amount"] = c.exaggerate->amount;
      if (c.exaggerate->stretch > 0) e["stretch"] = c.exaggerate->stretch;
      if (!c.exaggerate->joints.empty()) e["joints"] = c.exaggerate->joints;
      if (c.exaggerate->last >= 0) e["frames"] = {c.exaggerate->first, c.exaggerate->last};
      if (!c.exaggerate->sigma1.empty())
        e["sigma_range"] = {c.exaggerate->sigma1, c.exaggerate->sigma2};
      if (!c.exaggerate->targets.empty()) {
        json t = json::object();
        for (const auto& [name, point] : c.exaggerate->targets) t[name] = point;
        e["targets"] = t;
      }
      j["exaggerate"] = e;
    }
    characters.push_back(j);
  }
  json out = {{"characters", characters}};
  if (!scene.contacts.empty()) {
    json contacts = json::array();
    for (const ContactSpec& c : scene.contacts) {
      json j = {{"a", c.a},           {"joint_a", c.jointA}, {"b", c.b}, {"joint_b", c.jointB},
                {"weight", c.weight}, {"blend_s", c.blendS}};
      if (c.last >= 0) j["frames"] = {c.first, c.last};
      contacts.push_back(j);
    }
    out["contacts"] = contacts;
  }
  // Names and paths that are not UTF-8 are written with U+FFFD; JSON must be UTF-8.
  return out.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

void writeScene(const Scene& scene, const std::string& path) {
  core::io::writeFileAtomically(path, formatScene(scene, path));
}

Scene readScene(const std::string& path) {
  return parseScene(core::io::readTextFile(path, core::io::kMaxSidecarBytes, "a scene file"), path);
}

}  // namespace trajex::scene

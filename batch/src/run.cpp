// One take through one operation, its record for --resume, the summary, and the local runner.

#include <dlfcn.h>
#include <openssl/evp.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "trajex/batch/batch.h"
#include "trajex/core/error.h"
#include "trajex/core/io/atomic_file.h"
#include "trajex/core/io/csv.h"
#include "trajex/core/io/formats.h"
#include "trajex/core/io/positions_csv.h"
#include "trajex/core/io/take_writer.h"
#include "trajex/ops/exaggerate.h"
#include "trajex/ops/load.h"
#include "trajex/ops/report_json.h"
#include "trajex/ops/retarget.h"
#include "trajex/ops/segment.h"
#include "trajex/segmentation/segments_io.h"
#ifdef TRAJEX_BATCH_HAS_VIS
#include "trajex/vis/offscreen.h"
#include "trajex/vis/scene_view.h"
#endif

namespace trajex::batch {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {
bool writesLengths(Op op) {
  return op == Op::Positions || op == Op::Exaggerate || op == Op::Retarget;
}
}  // namespace

std::string canonicalOptions(const OpOptions& o) {
  std::ostringstream s;
  s.precision(17);
  s << "op=" << core::choiceName(o.op) << " fps=" << o.fps;
  // Only when it is not the default, so records of BVH batches made before glTF still match.
  if ((o.op == Op::Exaggerate || o.op == Op::Retarget) && o.takeExtension != ".bvh")
    s << " take=" << o.takeExtension;
  // Named only when chosen, so records written before --units existed still match.
  if (o.units != core::OutputUnits::File && writesLengths(o.op))
    s << " units=" << core::choiceName(o.units);
  switch (o.op) {
    case Op::Positions:
      break;
    case Op::Exaggerate:
      s << " sigma=" << o.sigma.toString()
        << " amount=" << (std::isnan(o.amount) ? std::string("sigma^2") : std::to_string(o.amount))
        << " keep_feet=" << o.keepFeet;
      break;
    case Op::Retarget:
      s << " age=" << o.age << " height=" << o.height << " method=" << core::choiceName(o.method);
      break;
    case Op::Segment:
      s << " method=" << core::choiceName(o.segmentMethod) << " labels=" << o.labels
        << " tolerance_s=" << o.toleranceS;
      break;
    case Op::Render:
      s << " frame=" << o.frame << " size=" << o.size;
      break;
  }
  return s.str();
}

std::vector<std::string> outputPaths(const Job& job, const OpOptions& options,
                                     const std::string& outDir) {
  const bool take = options.op == Op::Exaggerate || options.op == Op::Retarget;
  return {(fs::path(outDir) / job.relative).string() +
          (take ? options.takeExtension : std::string(core::choiceRow(options.op).extension))};
}

void validateOptions(const OpOptions& o) {
  if (!std::isfinite(o.fps) || o.fps <= 0 || o.fps > 1e5)
    throw core::InputError("--fps", 0, "expected a frame rate above 0 and at most 100000");
  (void)core::io::writerFor("take" + o.takeExtension, core::io::OutputKind::Take, "--take-format");
  if (o.units != core::OutputUnits::File && !writesLengths(o.op))
    throw core::InputError("--units", 0,
                           std::string(core::choiceName(o.op)) +
                               " writes no lengths; --units is for positions, exaggerate and "
                               "retarget");
  if (o.op == Op::Exaggerate || o.op == Op::Retarget)
    (void)core::io::takeUnits(o.units, "take" + o.takeExtension,
                              "--take-format " + o.takeExtension.substr(1));
  switch (o.op) {
    case Op::Exaggerate:
      if (!std::isnan(o.amount) && (!std::isfinite(o.amount) || o.amount < 0 || o.amount > 100))
        throw core::InputError("--amount", 0, "expected a number from 0 to 100 (s^2)");
      break;
    case Op::Retarget:
      (void)ops::childProportions(o.height > 0 ? 0 : o.age, o.height);
      break;
    case Op::Render:
#ifdef TRAJEX_BATCH_HAS_VIS
      try {
        (void)vis::parseSize(o.size);
      } catch (const core::InputError& e) {
        throw e.within("--size");
      }
#else
      throw core::InputError("--op", 0,
                             "this trajex was built without rendering (TRAJEX_BUILD_VIS=OFF)");
#endif
      break;
    case Op::Segment:
      // Read once here, so that a label file that is not a regular file, too large or malformed
      // stops the batch before any take instead of failing every one.
      if (!o.labels.empty()) (void)segmentation::readLabels(o.labels);
      break;
    case Op::Positions:
      break;
  }
}

std::string recordPath(const Job& job, const std::string& outDir) {
  return (fs::path(outDir) / job.relative).string() + ".trajex.json";
}

namespace {

// OpenSSL's digest functions, from libcrypto opened on the first hash (batch --resume) rather
// than linked: loaded at start, it cost every trajex command, `trajex --version` too, about
// 3 ms and 120 page faults.
struct Sha256Functions {
  decltype(&EVP_MD_CTX_new) newContext;
  decltype(&EVP_MD_CTX_free) freeContext;
  decltype(&EVP_sha256) sha256;
  decltype(&EVP_DigestInit_ex) init;
  decltype(&EVP_DigestUpdate) update;
  decltype(&EVP_DigestFinal_ex) final;
};

const Sha256Functions& sha256Functions() {
  static const Sha256Functions functions = [] {
    void* library = ::dlopen(TRAJEX_LIBCRYPTO_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!library)
      throw std::runtime_error(std::string("cannot load OpenSSL's " TRAJEX_LIBCRYPTO_SONAME
                                           " for the inputs' SHA-256: ") +
                               ::dlerror());
    auto symbol = [&]<class F>(F& f, const char* name) {
      f = reinterpret_cast<F>(::dlsym(library, name));
      if (!f) throw std::runtime_error(std::string(TRAJEX_LIBCRYPTO_SONAME " has no ") + name);
    };
    Sha256Functions f{};
    symbol(f.newContext, "EVP_MD_CTX_new");
    symbol(f.freeContext, "EVP_MD_CTX_free");
    symbol(f.sha256, "EVP_sha256");
    symbol(f.init, "EVP_DigestInit_ex");
    symbol(f.update, "EVP_DigestUpdate");
    symbol(f.final, "EVP_DigestFinal_ex");
    return f;
  }();
  return functions;
}

}  // namespace

std::string fileSha256(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path, 0, "cannot open the file");
  const Sha256Functions& evp = sha256Functions();
  std::unique_ptr<EVP_MD_CTX, decltype(evp.freeContext)> ctx(evp.newContext(), evp.freeContext);
  if (!ctx || !evp.init(ctx.get(), evp.sha256(), nullptr))
    throw std::runtime_error("OpenSSL could not start a SHA-256");
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    evp.update(ctx.get(), buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  evp.final(ctx.get(), digest, &length);
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 15];
  }
  return out;
}

std::string resultToJson(const TakeResult& r) {
  json figures = json::object();
  json order = json::array();
  for (const auto& [name, value] : r.figures) {
    figures[name] = value;
    order.push_back(name);
  }
  return json{{"take", r.take},          {"ok", r.ok},         {"reused", r.reused},
              {"error", r.error},        {"frames", r.frames}, {"duration_s", r.durationS},
              {"elapsed_s", r.elapsedS}, {"figures", figures}, {"figure_order", order}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

TakeResult resultFromJson(const std::string& text) {
  const json j = json::parse(text);
  TakeResult r;
  r.take = j.at("take").get<std::string>();
  r.ok = j.at("ok").get<bool>();
  r.reused = j.at("reused").get<bool>();
  r.error = j.at("error").get<std::string>();
  r.frames = j.at("frames").get<int>();
  r.durationS = j.at("duration_s").get<double>();
  r.elapsedS = j.at("elapsed_s").get<double>();
  for (const auto& name : j.at("figure_order"))
    r.figures.emplace_back(name.get<std::string>(),
                           j.at("figures").at(name.get<std::string>()).get<double>());
  return r;
}

namespace {

double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

#ifdef TRAJEX_BATCH_HAS_VIS
std::mutex renderMutex;  // one GL context at a time: X11/GLX across threads is not safe here
#endif

// Runs the operation on a loaded take, writes its outputs, returns its figures.
std::vector<std::pair<std::string, double>> process(const core::io::Take& take, const Job& job,
                                                    const OpOptions& o,
                                                    const std::vector<std::string>& outputs) {
  const double fps = take.motion.fps();
  const core::Trajectories positions = ops::positions(take);
  std::vector<std::pair<std::string, double>> figures;
  // Every op that writes lengths says what unit they are in; a glTF take is in metres.
  const core::OutputUnits takeUnits =
      core::io::takeUnits(o.units, "take" + o.takeExtension, o.takeExtension);
  auto metresPerUnit = [&](const core::Skeleton& written, core::OutputUnits units) {
    figures.emplace_back("metres_per_unit",
                         core::outputLengthUnit(units, written.lengthUnit()).metresPerUnit);
  };
  switch (o.op) {
    case Op::Positions:
      core::io::writePositionsCsv(
          outputs[0], ops::jointNames(take.skeleton), positions, take.motion.frameTime(),
          {.scale = core::lengthScale(o.units, take.skeleton.lengthUnit())});
      figures.emplace_back("joints", take.skeleton.jointCount());
      metresPerUnit(take.skeleton, o.units);
      break;
    case Op::Exaggerate: {
      ops::ExaggerateRequest request;
      ops::FilterRequest filter;
      filter.mode = core::FilterMode::Cartoon;
      filter.params.sigma = o.sigma;
      filter.params.amount = o.amount;
      request.filter = filter;
      request.keepFeet = o.keepFeet;
      request.threads = o.ikThreads;
      const ops::ExaggerateResult r = ops::exaggerate(take, positions, request);
      core::io::writeTake(outputs[0], r.skeleton, r.motion,
                          core::lengthScale(o.units, r.skeleton.lengthUnit()));
      figures = {
          {"bone_change_before_ik", r.report.ik.boneChangeBeforeIk},
          {"bone_error_after_ik", r.report.ik.ik.boneLengthError},
          {"tracking_rms", r.report.ik.trackingRms},
          {"foot_skate_after_m_per_s", r.report.ik.ik.footSkateResult * r.report.metresPerUnit}};
      metresPerUnit(r.skeleton, takeUnits);
      break;
    }
    case Op::Retarget: {
      ops::RetargetRequest request;
      request.age = o.height > 0 ? 0 : o.age;
      request.height = o.height;
      request.method = o.method;
      const ops::RetargetResult r = ops::retarget(take, request);
      core::io::writeTake(outputs[0], r.skeleton, r.motion,
                          core::lengthScale(o.units, r.skeleton.lengthUnit()));
      const core::RetargetReport& c = r.report.child;
      figures = {{"child_stature_m", c.targetStature},
                 {"foot_skate_m_per_s", c.child.footSkate},
                 {"source_foot_skate_m_per_s", c.source.footSkate},
                 {"progress_gap_end_m", c.progressGapEnd},
                 {"bone_error_after_ik", c.boneLengthError}};
      metresPerUnit(r.skeleton, takeUnits);
      break;
    }
    case Op::Segment: {
      segmentation::SegmentRequest request;
      request.method = o.segmentMethod;
      const ops::SegmentResult r = ops::segment(take, positions, request);
      core::io::writeFileAtomically(
          outputs[0], segmentation::formatSegmentsCsv(r.segments, take.motion.frameTime()));
      figures.emplace_back("segments", static_cast<double>(r.segments.size()));
      if (!o.labels.empty()) {
        ops::EvaluateRequest evaluate;
        evaluate.labels = o.labels;
        evaluate.trial = fs::path(job.input).stem().string();
        evaluate.toleranceS = o.toleranceS;
        evaluate.fps = fps;
        // Takes that are not a labelled trial get no F1.
        if (segmentation::readLabels(o.labels).count(evaluate.trial))
          figures.emplace_back(
              "f1",
              ops::evaluate(evaluate, r.cuts, take.motion.frameCount(), job.input).evaluation.f1);
      }
      break;
    }
    case Op::Render: {
#ifdef TRAJEX_BATCH_HAS_VIS
      const auto [width, height] = vis::parseSize(o.size);
      const int frame = o.frame >= 0 ? std::min(o.frame, take.motion.frameCount() - 1)
                                     : take.motion.frameCount() / 2;
      std::lock_guard lock(renderMutex);
      vis::OffscreenWindow window(width, height);
      vis::SceneView view;
      view.addCharacter(vis::characterInput("", take.skeleton, positions));
      window.show(view.renderer());
      view.setFrame(frame);
      view.frameCamera(frame, frame, window.aspect());
      vis::writePng(outputs[0], window.capture());
      figures.emplace_back("frame", frame);
#else
      throw core::InputError("--op", 0,
                             "this trajex was built without rendering (TRAJEX_BUILD_VIS=OFF)");
#endif
      break;
    }
  }
  return figures;
}

}  // namespace

TakeResult runTake(const Job& job, const OpOptions& options, const std::string& outDir,
                   bool resume) {
  const double start = seconds();
  TakeResult result;
  result.take = job.relative;
  const std::vector<std::string> outputs = outputPaths(job, options, outDir);
  const std::string record = recordPath(job, outDir);
  try {
    const std::string inputHash = fileSha256(job.input);
    const std::string optionsLine = canonicalOptions(options);
    if (resume) {
      std::error_code ec;
      bool complete = fs::exists(record, ec);
      for (const auto& o : outputs) complete = complete && fs::exists(o, ec);
      if (complete) {
        std::ifstream in(record);
        const json r = json::parse(in, nullptr, false);
        // The outputs must be the ones the record wrote: a truncated or edited one is redone.
        bool outputsIntact = r.is_object() && r.contains("outputs_sha256") &&
                             r["outputs_sha256"].is_array() &&
                             r["outputs_sha256"].size() == outputs.size();
        for (std::size_t i = 0; outputsIntact && i < outputs.size(); ++i)
          outputsIntact = r["outputs_sha256"][i].is_string() &&
                          r["outputs_sha256"][i].get<std::string>() == fileSha256(outputs[i]);
        if (!r.is_discarded() && outputsIntact && r.value("input_sha256", "") == inputHash &&
            r.value("options", "") == optionsLine && r.contains("result") &&
            (job.skeleton.empty() || r.value("skeleton_sha256", "") == fileSha256(job.skeleton))) {
          TakeResult kept =
              resultFromJson(r["result"].dump(-1, ' ', false, json::error_handler_t::replace));
          kept.reused = true;
          return kept;
        }
      }
    }
    const core::io::Take take = ops::load({job.input, job.skeleton, options.fps});
    result.frames = take.motion.frameCount();
    result.durationS = take.motion.duration();
    fs::create_directories(fs::path(outputs[0]).parent_path());
    result.figures = process(take, job, options, outputs);
    result.ok = true;
    result.elapsedS = seconds() - start;
    std::vector<std::string> outputHashes;
    for (const std::string& o : outputs) outputHashes.push_back(fileSha256(o));
    // The record goes last: a run killed before it leaves the take to be redone.
    const json r = {
        {"trajex_record", 1},
        {"input", job.input},
        {"input_sha256", inputHash},
        {"skeleton", take.skeletonPath},
        {"skeleton_sha256", take.skeletonPath.empty() ? "" : fileSha256(take.skeletonPath)},
        {"options", optionsLine},
        {"outputs", outputs},
        {"outputs_sha256", outputHashes},
        {"result", json::parse(resultToJson(result))}};
    core::io::writeFileAtomically(record, ops::dump(r));
  } catch (const std::exception& e) {
    result.ok = false;
    result.error = e.what();
    result.elapsedS = seconds() - start;
    // A failed take leaves no outputs behind, not even stale ones from an earlier run.
    std::error_code ec;
    for (const auto& o : outputs) fs::remove(o, ec);
    fs::remove(record, ec);
  }
  return result;
}

void writeSummary(const std::string& outDir, const OpOptions& options,
                  std::vector<TakeResult> results) {
  std::sort(results.begin(), results.end(),
            [](const TakeResult& a, const TakeResult& b) { return a.take < b.take; });
  std::vector<std::string> figureNames;
  for (const auto& r : results)
    for (const auto& f : r.figures)
      if (std::find(figureNames.begin(), figureNames.end(), f.first) == figureNames.end())
        figureNames.push_back(f.first);
  std::ostringstream csv;
  csv.precision(10);
  csv << "take,status,resumed,error,frames,duration_s,elapsed_s";
  for (const auto& n : figureNames) csv << ',' << n;
  csv << '\n';
  json rows = json::array();
  int failed = 0;
  for (const auto& r : results) {
    failed += !r.ok;
    csv << core::io::csvField(r.take) << ',' << (r.ok ? "ok" : "failed") << ','
        << (r.reused ? 1 : 0) << ',' << core::io::csvField(r.error) << ',' << r.frames << ','
        << r.durationS << ',' << r.elapsedS;
    json figures = json::object();
    for (const auto& n : figureNames) {
      csv << ',';
      for (const auto& f : r.figures)
        if (f.first == n) {
          csv << f.second;
          figures[n] = f.second;
        }
    }
    csv << '\n';
    rows.push_back({{"take", r.take},
                    {"status", r.ok ? "ok" : "failed"},
                    {"resumed", r.reused},
                    {"error", r.error},
                    {"frames", r.frames},
                    {"duration_s", r.durationS},
                    {"elapsed_s", r.elapsedS},
                    {"figures", figures}});
  }
  const json summary = {{"op", core::choiceName(options.op)},
                        {"options", canonicalOptions(options)},
                        {"units", core::choiceName(options.units)},
                        {"takes", results.size()},
                        {"failed", failed},
                        {"results", rows}};
  fs::create_directories(outDir);
  core::io::writeFileAtomically((fs::path(outDir) / "summary.csv").string(), csv.str());
  core::io::writeFileAtomically((fs::path(outDir) / "summary.json").string(), ops::dump(summary));
}

Progress::Progress(int total) : total_(total), start_(seconds()), terminal_(isatty(2) != 0) {}

void Progress::done(const TakeResult& result) {
  ++done_;
  failed_ += !result.ok;
  if (!terminal_) return;
  const double elapsed = seconds() - start_;
  const double rate = elapsed > 0 ? done_ / elapsed : 0;
  const double eta = rate > 0 ? (total_ - done_) / rate : 0;
  std::fprintf(stderr, "\r%d/%d takes, %d failed, %.1f takes/s, ETA %.0f s   ", done_, total_,
               failed_, rate, eta);
  std::fflush(stderr);
}

void Progress::finish() {
  if (terminal_) std::fprintf(stderr, "\n");
}

std::vector<TakeResult> runLocal(const std::vector<Job>& jobs, const OpOptions& options,
                                 const std::string& outDir, bool resume, int threads) {
  std::vector<TakeResult> results(jobs.size());
  Progress progress(static_cast<int>(jobs.size()));
  std::mutex mutex;
  // One take per task, handed out dynamically: a slow take does not hold up a share of others.
  tbb::task_arena arena(std::max(1, threads));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, jobs.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            results[i] = runTake(jobs[i], options, outDir, resume);
            std::lock_guard lock(mutex);
            progress.done(results[i]);
          }
        },
        tbb::simple_partitioner());
  });
  progress.finish();
  return results;
}

}  // namespace trajex::batch
